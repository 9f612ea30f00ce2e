#include <algorithm>
#include <cmath>
#include <fsi/ElasticStructure.hpp>
#include <fsi/Error.hpp>
#include <sph/Geometry.hpp>

#include "Vec3Ops.hpp"

namespace fsi {

namespace {

using vec::add;
using vec::closestOnSegment;
using vec::closestOnTriangle;
using vec::dot;
using vec::scale;
using vec::sub;

/// The nearest point of the wetted facets to p.
Vec3 nearestWetted(const SolidMesh& m, const std::vector<const Facet*>& facets, const Vec3& p) {
  Vec3 best{};
  double bestD = INFINITY;
  auto consider = [&](const Vec3& q) {
    const Vec3 d = sub(p, q);
    const double dd = dot(d, d);
    if (dd < bestD) {
      bestD = dd;
      best = q;
    }
  };
  for (const Facet* f : facets) {
    const auto& c = f->corners;
    if (m.dim == 2) {
      consider(closestOnSegment(p, m.nodes[c[0]], m.nodes[c[1]]));
    } else {
      consider(closestOnTriangle(p, m.nodes[c[0]], m.nodes[c[1]], m.nodes[c[2]]));
      if (c.size() == 4)
        consider(closestOnTriangle(p, m.nodes[c[0]], m.nodes[c[2]], m.nodes[c[3]]));
    }
  }
  return best;
}

}  // namespace

ElasticStructure::ElasticStructure(const SolidSpec& spec, double dp)
    : spec_(spec), solid_(spec.solid) {
  const SolidMesh& m = solid_.mesh();
  const std::string who = "solid '" + spec.solid.name + "': ";
  if (spec.wetted.empty()) throw Error(who + "name the wetted boundary groups (wetted = [...])");
  if (spec.layers < 1) throw Error(who + "layers must be >= 1");
  std::vector<const Facet*> wet;
  for (const std::string& g : spec.wetted) {
    const auto it = m.groups.find(g);
    if (it == m.groups.end())
      throw Error(who + "wetted group '" + g + "' is not in the mesh (groups: " + m.groupList() +
                  ")");
    for (const Facet& f : it->second) wet.push_back(&f);
  }
  for (const Vec3& x : m.nodes) centroid_ = add(centroid_, x);
  centroid_ = scale(centroid_, 1.0 / static_cast<double>(m.nodes.size()));

  // Lattice sites of spacing dp aligned with the mesh's bounding box.
  const int D = m.dim;
  Vec3 lo{INFINITY, INFINITY, D == 2 ? 0.0 : INFINITY},
      hi{-INFINITY, -INFINITY, D == 2 ? 0.0 : -INFINITY};
  for (const Vec3& x : m.nodes)
    for (int d = 0; d < D; ++d) {
      lo[d] = std::min(lo[d], x[d]);
      hi[d] = std::max(hi[d], x[d]);
    }
  const std::vector<double> zero(solid_.dofs(), 0.0);
  std::array<long, 3> n{1, 1, 1};
  for (int d = 0; d < D; ++d) n[d] = sph::latticeSites(lo[d], hi[d], dp);
  for (long k = 0; k < n[2]; ++k)
    for (long j = 0; j < n[1]; ++j)
      for (long i = 0; i < n[0]; ++i) {
        Vec3 x{lo[0] + (static_cast<double>(i) + 0.5) * dp,
               lo[1] + (static_cast<double>(j) + 0.5) * dp,
               D == 3 ? lo[2] + (static_cast<double>(k) + 0.5) * dp : 0.0};
        Binding b;
        if (!bind(x, b)) continue;
        const Vec3 q = nearestWetted(m, wet, x);
        const Vec3 toSurface = sub(q, x);
        if (std::sqrt(dot(toSurface, toSurface)) >= spec.layers * dp) continue;
        // The point as the element's image of xi (exact rigid motions).
        const Vec3 X = interpolate(b, zero, true);
        // mDBC ghost node: the mirror across the wetted surface, bound to
        // the element holding it when there is one.
        const Vec3 g = scale(toSurface, 2.0);
        Binding gb;
        if (!bind(add(X, g), gb)) gb = Binding();
        points_.push_back(X);
        ghosts_.push_back(g);
        pointBind_.push_back(b);
        ghostBind_.push_back(gb);
      }
  if (points_.empty())
    throw Error(who + "no particle site of spacing " + std::to_string(dp) +
                " m lies inside the mesh near its wetted groups: the solid is thinner than the "
                "particle spacing, or the wetted groups are wrong");
  for (const SolidProbe& p : spec.probes) {
    Binding b;
    if (!bind(p.position, b)) throw Error(who + "probe '" + p.name + "' lies outside the mesh");
    probeBind_.push_back(b);
  }
  nodal_.assign(solid_.dofs(), 0.0);
}

bool ElasticStructure::bind(const Vec3& x, Binding& b) const {
  if (!solid_.locate(x, b.element, b.xi)) return false;
  solid_.shapeFunctions(b.element, b.xi, b.N);
  return true;
}

Vec3 ElasticStructure::interpolate(const Binding& b, const std::vector<double>& field,
                                   bool addReference) const {
  const SolidMesh& m = solid_.mesh();
  const std::vector<double>& N = b.N;
  const std::size_t* c = m.element(b.element);
  const std::size_t D = static_cast<std::size_t>(m.dim);
  Vec3 out{};
  for (std::size_t a = 0; a < N.size(); ++a)
    for (std::size_t d = 0; d < D; ++d)
      out[d] += N[a] * ((addReference ? m.nodes[c[a]][d] : 0.0) + field[c[a] * D + d]);
  return out;
}

void ElasticStructure::interfaceState(InterfaceState& out) const {
  const std::size_t n = points_.size();
  out.position.resize(n);
  out.velocity.resize(n);
  out.ghost.resize(n);
  const auto& u = solid_.displacement();
  const auto& v = solid_.velocity();
  for (std::size_t k = 0; k < n; ++k) {
    out.position[k] = interpolate(pointBind_[k], u, true);
    out.velocity[k] = interpolate(pointBind_[k], v, false);
    if (ghostBind_[k].element != Binding().element)
      out.ghost[k] = sub(interpolate(ghostBind_[k], u, true), out.position[k]);
    else
      out.ghost[k] = ghosts_[k];
  }
}

void ElasticStructure::setLoads(const InterfaceLoads& loads) {
  const SolidMesh& m = solid_.mesh();
  const std::size_t D = static_cast<std::size_t>(m.dim);
  std::fill(nodal_.begin(), nodal_.end(), 0.0);
  for (std::size_t k = 0; k < loads.size(); ++k) {
    const Binding& b = pointBind_[loads.point[k]];
    const std::vector<double>& N = b.N;
    const std::size_t* c = m.element(b.element);
    for (std::size_t a = 0; a < N.size(); ++a)
      for (std::size_t d = 0; d < D; ++d)
        nodal_[c[a] * D + d] += N[a] * (loads.pressure[k][d] + loads.viscous[k][d]);
  }
  solid_.setNodalForces(nodal_);
}

bool ElasticStructure::covers(const Vec3& x) const {
  std::size_t e = 0;
  Vec3 xi{};
  return solid_.locate(x, e, xi);
}

void ElasticStructure::probe(std::size_t k, Vec3& u, Vec3& v) const {
  u = interpolate(probeBind_.at(k), solid_.displacement(), false);
  v = interpolate(probeBind_.at(k), solid_.velocity(), false);
}

}  // namespace fsi
