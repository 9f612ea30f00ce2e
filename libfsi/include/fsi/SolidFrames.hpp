#pragma once
/// \file SolidFrames.hpp
/// An elastic solid's frame as a VTK XML unstructured grid (.vtu): the
/// elements (quadratic cells as VTK's quadratic types) at their current
/// positions, with point data `displacement` and `velocity` [m, m/s],
/// `green_lagrange_strain` and `cauchy_stress` [Pa] (6-component symmetric
/// tensors, VTK's order xx, yy, zz, xy, yz, xz), `von_mises` [Pa], and
/// the simulated time as field data TimeValue.
#include <filesystem>
#include <fsi/ElasticSolid.hpp>

namespace fsi {

/// Writes `file` through a temporary file renamed when complete, so that a
/// frame is complete or absent. Throws fsi::Error when it cannot.
void writeSolidFrame(const ElasticSolid& solid, const std::filesystem::path& file);

/// Von Mises equivalent stress of a Cauchy stress (Voigt order).
double vonMises(const Sym6& s);

}  // namespace fsi
