#pragma once
/// \file NewtonFailure.hpp
/// The message's note when an elastic solid's Newton solve fails (internal
/// to libfsi). Kept out of ElasticSolid.cpp: code added there changes how
/// the compiler inlines and contracts that file's element kernels, and the
/// last bits of every solid's results with them.
#include <petscts.h>

#include <cstddef>
#include <fsi/SolidMesh.hpp>
#include <string>

namespace fsi {

/// "; at the last Newton iterate element E (0-based, nodes ...) has det F =
/// X (inverted)": the element whose deformation gradient has the smallest
/// determinant (NaN first) at the last iterate of ts's SNES; "" when there
/// is no iterate of `ndof` entries.
std::string newtonFailureNote(TS ts, const SolidMesh& mesh, std::size_t ndof);

}  // namespace fsi
