#include <algorithm>
#include <cmath>
#include <fsi/BodyParticles.hpp>
#include <fsi/Error.hpp>
#include <fsi/RigidStructure.hpp>
#include <numbers>
#include <sph/Eos.hpp>
#include <sph/Geometry.hpp>

namespace fsi {

namespace {

/// Whether a point lies inside the body's shape (grown by `grow`).
template <int D>
bool insideShape(const BodySpec& b, const std::array<double, D>& x, double grow) {
  if (b.shape == BodySpec::Shape::Box) {
    for (int d = 0; d < D; ++d)
      if (x[d] < b.box.min[d] - grow || x[d] > b.box.max[d] + grow) return false;
    return true;
  }
  double r2 = 0.0;
  for (int d = 0; d < D; ++d) {
    if (D == 3 && d == b.axis) {
      if (std::abs(x[d] - b.centre[d]) > 0.5 * b.length + grow) return false;
      continue;
    }
    r2 += (x[d] - b.centre[d]) * (x[d] - b.centre[d]);
  }
  return r2 <= (b.radius + grow) * (b.radius + grow);
}

/// A point's distances in a cylinder (a disc in 2D): r from the axis, the
/// radial depth radius - r, and the axial depth to the nearer end cap
/// (infinite in 2D).
struct CylinderDepths {
  double r, radial, axial;
};
template <int D>
CylinderDepths cylinderDepths(const BodySpec& b, const std::array<double, D>& x) {
  double r2 = 0.0;
  for (int d = 0; d < D; ++d)
    if (!(D == 3 && d == b.axis)) r2 += (x[d] - b.centre[d]) * (x[d] - b.centre[d]);
  const double r = std::sqrt(r2);
  const double axial = D == 3 ? 0.5 * b.length - std::abs(x[b.axis] - b.centre[b.axis]) : INFINITY;
  return {r, b.radius - r, axial};
}

/// Distance from a point inside the shape to its surface.
template <int D>
double depthInShape(const BodySpec& b, const std::array<double, D>& x) {
  if (b.shape == BodySpec::Shape::Box) {
    double depth = INFINITY;
    for (int d = 0; d < D; ++d) depth = std::min({depth, x[d] - b.box.min[d], b.box.max[d] - x[d]});
    return depth;
  }
  const CylinderDepths c = cylinderDepths<D>(b, x);
  return std::min(c.axial, c.radial);
}

/// The mDBC ghost offset of a point inside the shape: twice the vector to
/// the nearest point of its surface.
template <int D>
std::array<double, D> ghostInShape(const BodySpec& b, const std::array<double, D>& x) {
  if (b.shape == BodySpec::Shape::Box) return sph::ghostInsideBox<D>(b.box, x);
  std::array<double, D> g{};
  const CylinderDepths c = cylinderDepths<D>(b, x);
  if (c.axial < c.radial) {
    g[b.axis] = 2.0 * c.axial * (x[b.axis] >= b.centre[b.axis] ? 1.0 : -1.0);
  } else if (c.r > 0.0) {
    for (int d = 0; d < D; ++d)
      if (!(D == 3 && d == b.axis)) g[d] = 2.0 * c.radial * (x[d] - b.centre[d]) / c.r;
  }
  return g;
}

template <int D>
Vec3 centreOf(const BodySpec& b) {
  if (b.shape == BodySpec::Shape::Cylinder) return b.centre;
  Vec3 c{};
  for (int d = 0; d < D; ++d) c[d] = 0.5 * (b.box.min[d] + b.box.max[d]);
  return c;
}

}  // namespace

/// Rigid-body parameters from the shape (2D: per metre of depth, moving in
/// the x-y plane).
template <int D>
RigidBodyParams rigidBodyParams(const BodySpec& b, const sph::CaseParams& fluid) {
  const std::string who = "body '" + b.name + "'";
  RigidBodyParams p;
  p.name = b.name;
  p.position = centreOf<D>(b);
  p.dofs = b.dofs;
  p.substeps = b.substeps;
  p.options_prefix = b.options_prefix;
  for (int d = 0; d < 3; ++d) p.gravity[d] = fluid.gravityVector()[d];
  if (D == 2) {
    p.gravity[2] = 0.0;
    for (int k : {2, 3, 4}) p.dofs[static_cast<std::size_t>(k)].mode = Dof::Mode::Fixed;
  }
  double volume = 0.0;
  Mat3 unitInertia{};
  if (b.shape == BodySpec::Shape::Box) {
    Vec3 size{1.0, 1.0, 1.0};
    for (int d = 0; d < D; ++d) size[d] = b.box.max[d] - b.box.min[d];
    volume = size[0] * size[1] * size[2];
    unitInertia = boxInertia(1.0, size);
  } else {
    const double len = D == 2 ? 1.0 : b.length;
    volume = std::numbers::pi * b.radius * b.radius * len;
    unitInertia = cylinderInertia(1.0, b.radius, len, D == 2 ? 2 : b.axis);
  }
  if (b.mass)
    p.mass = *b.mass;
  else if (b.density > 0.0)
    p.mass = b.density * volume;
  else
    throw Error(who + ": give its density or its mass");
  if (b.inertia)
    p.inertia = *b.inertia;
  else
    for (int k = 0; k < 9; ++k) p.inertia[k] = p.mass * unitInertia[k];
  return p;
}

[[gnu::noinline]] double latticeCoordinate(double lo, long i, double dp) {
  return lo + (static_cast<double>(i) + 0.5) * dp;
}

template <int D>
BodyPoints bodyPoints(const BodySpec& b, double dp) {
  if (b.layers < 1) throw Error("body '" + b.name + "': layers must be >= 1");
  BodyPoints out;
  // Lattice sites of spacing dp aligned with the box (or centred on the
  // cylinder) between dp/2 and dp/2 + `layers` spacings under the surface:
  // the outer layer dp/2 inside it, as a wall's (a box's sites lie at
  // depths dp/2, 3 dp/2, ... exactly; a cylinder's sites at its surface
  // are left out, which took the fluid's first layer to within 0.12 dp of
  // them). The tolerance keeps a site and its mirror image through the
  // centre together whatever the rounding of their coordinates (a disc of
  // R = 10 dp lost its site at x = c + R and kept the one at c - R).
  std::array<double, D> lo, hi;
  for (int d = 0; d < D; ++d) {
    lo[d] = b.shape == BodySpec::Shape::Box ? b.box.min[d] : b.centre[d] - b.radius - 0.5 * dp;
    hi[d] = b.shape == BodySpec::Shape::Box ? b.box.max[d] : b.centre[d] + b.radius + 0.5 * dp;
    if (b.shape == BodySpec::Shape::Cylinder && D == 3 && d == b.axis) {
      lo[d] = b.centre[d] - 0.5 * b.length;
      hi[d] = b.centre[d] + 0.5 * b.length;
    }
  }
  std::array<long, D> n, i{};
  for (int d = 0; d < D; ++d) n[d] = sph::latticeSites(lo[d], hi[d], dp);
  while (true) {
    std::array<double, D> x;
    for (int d = 0; d < D; ++d) x[d] = latticeCoordinate(lo[d], i[d], dp);
    const double depth = depthInShape<D>(b, x);
    const double tol = 1e-9 * dp;
    if (depth >= 0.5 * dp - tol && depth < (b.layers + 0.5) * dp - tol) {
      const std::array<double, D> ghost = ghostInShape<D>(b, x);
      Vec3 p{}, g{};
      for (int d = 0; d < D; ++d) {
        p[d] = x[d];
        g[d] = ghost[d];
      }
      out.position.push_back(p);
      out.ghost.push_back(g);
    }
    int d = 0;
    for (; d < D; ++d) {
      if (++i[d] < n[d]) break;
      i[d] = 0;
    }
    if (d == D) break;
  }
  if (out.position.empty())
    throw Error("body '" + b.name + "' is smaller than the particle spacing");
  return out;
}

template <int D>
std::unique_ptr<Structure> makeRigidStructure(const BodySpec& b, const sph::CaseParams& fluid) {
  BodyPoints pts = bodyPoints<D>(b, fluid.numerics.spacing);
  return std::make_unique<RigidStructure>(rigidBodyParams<D>(b, fluid), std::move(pts.position),
                                          std::move(pts.ghost));
}

template <int D>
sph::Particles<D> particlesWithBodies(const sph::CaseParams& fluid,
                                      const std::vector<BodySpec>& bodies,
                                      const std::vector<std::unique_ptr<Structure>>& structures) {
  const sph::Murnaghan eos = sph::makeEos(fluid.fluid);
  sph::Particles<D> all = sph::buildParticles<D>(fluid, eos);
  const double dp = fluid.numerics.spacing;

  // Fluid where a body is, is not created (the body's outer layer sits dp/2
  // inside its surface, the fluid's first layer dp/2 outside).
  sph::Particles<D> P;
  for (std::size_t i = 0; i < all.size(); ++i) {
    std::array<double, D> x;
    for (int d = 0; d < D; ++d) x[d] = all.x[d][i];
    bool covered = false;
    for (const auto& b : bodies) covered = covered || (all.isFluid(i) && insideShape<D>(b, x, 0.0));
    if (all.isFluid(i) && !covered) {
      Vec3 x3{};
      for (int d = 0; d < D; ++d) x3[d] = x[d];
      for (const auto& s : structures) covered = covered || s->covers(x3);
    }
    std::array<double, D> ghost;
    for (int d = 0; d < D; ++d) ghost[d] = all.ghost[d][i];
    if (!covered)
      P.push(x, all.rho[i], all.mass[i], static_cast<sph::Kind>(all.kind[i]), all.group[i], ghost);
  }
  const double mass = eos.rho0 * (D == 2 ? dp * dp : dp * dp * dp);
  for (std::size_t k = 0; k < structures.size(); ++k) {
    const auto& points = structures[k]->referencePoints();
    const auto& ghosts = structures[k]->referenceGhosts();
    for (std::size_t j = 0; j < points.size(); ++j) {
      std::array<double, D> x, g;
      for (int d = 0; d < D; ++d) {
        x[d] = points[j][d];
        g[d] = ghosts[j][d];
      }
      P.push(x, sph::boundaryRestDensity<D>(fluid, eos, x), mass, sph::Kind::Structure,
             static_cast<std::int32_t>(k), g);
    }
  }
  return P;
}

template <int D>
std::vector<std::size_t> displacedFluid(const sph::CaseParams& fluid,
                                        const std::vector<BodySpec>& bodies,
                                        const std::vector<const Structure*>& structures) {
  const sph::Particles<D> all = sph::buildParticles<D>(fluid, sph::makeEos(fluid.fluid));
  std::vector<std::size_t> count(structures.size(), 0);
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (!all.isFluid(i)) continue;
    std::array<double, D> x;
    Vec3 x3{};
    for (int d = 0; d < D; ++d) x[d] = x3[d] = all.x[d][i];
    // As particlesWithBodies: the first body holding it, else the first
    // other structure covering it.
    std::size_t k = 0;
    for (; k < bodies.size(); ++k)
      if (insideShape<D>(bodies[k], x, 0.0)) break;
    if (k == bodies.size())
      for (k = bodies.size(); k < structures.size(); ++k)
        if (structures[k]->covers(x3)) break;
    if (k < structures.size()) ++count[k];
  }
  return count;
}

#define SPHFSI_INSTANTIATE(D)                                                           \
  template BodyPoints bodyPoints<D>(const BodySpec&, double);                           \
  template RigidBodyParams rigidBodyParams<D>(const BodySpec&, const sph::CaseParams&); \
  template std::unique_ptr<Structure> makeRigidStructure<D>(const BodySpec&,            \
                                                            const sph::CaseParams&);    \
  template sph::Particles<D> particlesWithBodies<D>(                                    \
      const sph::CaseParams&, const std::vector<BodySpec>&,                             \
      const std::vector<std::unique_ptr<Structure>>&);                                  \
  template std::vector<std::size_t> displacedFluid<D>(                                  \
      const sph::CaseParams&, const std::vector<BodySpec>&, const std::vector<const Structure*>&);
SPHFSI_INSTANTIATE(2)
SPHFSI_INSTANTIATE(3)
#undef SPHFSI_INSTANTIATE

}  // namespace fsi
