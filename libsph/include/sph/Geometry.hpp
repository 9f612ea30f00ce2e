#pragma once
/// \file Geometry.hpp
/// Builds the initial particle set of a case from its boxes.
#include <optional>
#include <sph/Eos.hpp>
#include <sph/Params.hpp>
#include <sph/Particles.hpp>
#include <vector>

namespace sph {

/// Fluid blocks, walls and gates on lattices of spacing dp: a block's
/// particles sit at min + (i + 1/2) dp, so a wall face and the fluid it
/// holds are exactly one spacing apart. Fluid inside a wall block or gate,
/// or inside a tank's wall layers, is not created. Gates that are removed
/// at t = 0 are not created. Fluid density is hydrostatic below each
/// block's top (when asked), wall density is hydrostatic below the highest
/// fluid top above it (never below rho0). Every wall particle carries its
/// mDBC ghost offset (Particles::ghost): a tank's through the nearest point
/// of its wetted box, a block's or gate's through its nearest face.
template <int D>
Particles<D> buildParticles(const CaseParams& p, const Murnaghan& eos);

/// Number of lattice sites of spacing dp that fill [lo, hi]: the nearest
/// whole number of spacings, at least one (every box's particles, at
/// lo + (i + 1/2) dp; a box not a whole number of dp is built to this).
long latticeSites(double lo, double hi, double dp);

/// The initial density of a boundary particle (a wall's, a gate's, a
/// structure's) at pos: hydrostatic below the highest fluid block's top
/// over it (within the kernel support 2h), never below rho0, so water at
/// rest beside it is in balance from the first step.
template <int D>
double boundaryRestDensity(const CaseParams& p, const Murnaghan& eos,
                           const std::array<double, D>& pos);

/// The mDBC ghost offset of a point inside a solid box: twice the vector to
/// its nearest face (used for wall blocks, gates and box bodies).
template <int D>
std::array<double, D> ghostInsideBox(const Box& b, const std::array<double, D>& pos);

/// A wetted face of a [[wall]]: the plane x[axis] = plane, the fluid on
/// the side `normal` (+1 or -1) points to, the face spanning [lo, hi] in
/// the other axes. The plane is where the particles put it: a wall's
/// sites are min + (i + 1/2) dp, and a box whose side is no whole number
/// of dp is rounded to the nearest (its max face moves by up to dp/2 from
/// the case's `max`, which is `nominal`).
struct WallFace {
  std::size_t wall = 0;  ///< index into CaseParams::walls
  int axis = 0;
  double normal = 1.0;
  double plane = 0.0;
  double nominal = 0.0;  ///< the plane as the case file gives it
  std::array<double, 3> lo{}, hi{};
  /// Signed distance of x from the face, positive on the fluid side.
  double distance(const std::array<double, 3>& x) const { return normal * (x[axis] - plane); }
  /// Whether x lies within the face's extent in its tangential axes.
  bool spans(const std::array<double, 3>& x, int dim, double tol) const {
    for (int d = 0; d < dim; ++d)
      if (d != axis && (x[d] < lo[d] - tol || x[d] > hi[d] + tol)) return false;
    return true;
  }
};

/// Every wetted face of the case's walls: a tank's inner faces (not its
/// open top), a block's outer faces.
std::vector<WallFace> wallFaces(const CaseParams& p);

/// The face a wall-pressure probe at x reads: the nearest face that x lies
/// on or in front of, within `reach` on the fluid side (and 1e-9 m behind
/// it, or on its nominal plane), and within its tangential extent; none if
/// there is no such face.
std::optional<WallFace> wallFaceAt(const CaseParams& p, const std::array<double, 3>& x,
                                   double reach);

/// The domain used when the case gives none: the bounding box of the
/// particles grown by 2h on every side and by its own height upward (room
/// for splashes).
template <int D>
Box defaultDomain(const Particles<D>& particles, double h);

}  // namespace sph
