#pragma once
/// \file Alpha2State.hpp
/// What a checkpoint needs of PETSc's TSALPHA2 beyond its public calls
/// (internal to libfsi; see Alpha2State.cpp).
#include <petscts.h>

#include <cstddef>

namespace fsi {

/// Copies TSALPHA2's acceleration of the last step (n entries, the one it
/// starts the next step from) to `a`; false (and `a` untouched) when the
/// next step restarts the integrator anyway (no step since TSSetUp or
/// TSRestartStep), the integrator is another (-<prefix>ts_type) or its
/// data does not have the expected layout.
bool saveAlpha2Acceleration(TS ts, std::size_t n, double* a);
/// After TS2SetSolution from a checkpoint: sets the acceleration the next
/// step starts from, so that it goes on as the saved run's did; false when
/// it cannot (the caller then restarts the integrator).
bool loadAlpha2Acceleration(TS ts, std::size_t n, const double* a);

}  // namespace fsi
