#pragma once
/// \file TimeStep.hpp
/// Time-step control: dt = min(CFL h / (c_max + max |mu_ij|),
/// CFL sqrt(h / |a|_max), 0.125 h^2 / nu, max_dt) from the last evaluation.
#include <sph/Params.hpp>
#include <sph/Simulation.hpp>

namespace sph::detail {

/// The limits from the evaluation's largest sound speed, largest |mu_ij| of
/// the artificial viscosity and largest squared acceleration.
DtLimits timeStepLimits(const CaseParams& params, double h, double cmax, double mumax,
                        double amax2);

}  // namespace sph::detail
