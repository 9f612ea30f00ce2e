#include "SurfaceMesh.hpp"

#include <cmath>
#include <fsi/BodyParticles.hpp>
#include <fsi/Error.hpp>
#include <limits>
#include <map>
#include <numbers>
#include <sph/Geometry.hpp>
#include <utility>

#include "../Vec3Ops.hpp"

namespace fsi {

using vec::add;
using vec::closestOnSegment;
using vec::closestOnTriangle;
using vec::cross;
using vec::dot;
using vec::norm;
using vec::scale;
using vec::sub;

namespace {

/// Unit normal of a facet as given (2D: the right of a -> b; 3D: (b-a) x (c-a)).
Vec3 rawNormal(int dim, const Vec3& a, const Vec3& b, const Vec3& c) {
  if (dim == 2) {
    const Vec3 t = sub(b, a);
    return scale(Vec3{t[1], -t[0], 0.0}, 1.0 / norm(t));
  }
  const Vec3 n = cross(sub(b, a), sub(c, a));
  return scale(n, 1.0 / norm(n));
}

}  // namespace

SurfaceMesh::SurfaceMesh(int dim, std::vector<Vec3> nodes,
                         std::vector<std::array<std::size_t, 3>> facets, std::string who)
    : dim_(dim), nodes_(std::move(nodes)), facets_(std::move(facets)), who_(std::move(who)) {
  if (dim_ != 2 && dim_ != 3) throw Error(who_ + ": the dimension must be 2 or 3");
  if (nodes_.empty()) throw Error(who_ + ": no nodes");
  if (facets_.empty()) throw Error(who_ + ": no facets");
  const std::size_t per = static_cast<std::size_t>(dim_);
  for (std::size_t f = 0; f < facets_.size(); ++f)
    for (std::size_t j = 0; j < per; ++j)
      if (facets_[f][j] >= nodes_.size())
        throw Error(who_ + ": facet " + std::to_string(f) + " names node " +
                    std::to_string(facets_[f][j]) + ", but there are " +
                    std::to_string(nodes_.size()) + " nodes");
  // Closed: every directed edge once, and its reverse once.
  std::map<std::pair<std::size_t, std::size_t>, int> edges;
  for (const auto& fa : facets_) {
    if (dim_ == 2) {
      if (fa[0] == fa[1])
        throw Error(who_ + ": a segment joins node " + std::to_string(fa[0]) + " to itself");
      ++edges[{fa[0], fa[1]}];
    } else {
      for (int j = 0; j < 3; ++j) ++edges[{fa[j], fa[(j + 1) % 3]}];
    }
  }
  for (const auto& [e, n] : edges) {
    // 2D: each directed segment once (closure is the node check below).
    const auto back = edges.find({e.second, e.first});
    const bool ok = n == 1 && (dim_ == 2 || (back != edges.end() && back->second == 1));
    if (!ok)
      throw Error(who_ + ": the surface is not closed and consistently oriented at " +
                  (dim_ == 2 ? "node " + std::to_string(e.first)
                             : "the edge of nodes " + std::to_string(e.first) + " and " +
                                   std::to_string(e.second)) +
                  " (each edge must belong to exactly two facets that traverse it in opposite "
                  "directions)");
  }
  if (dim_ == 2) {
    std::map<std::size_t, int> in, out;
    for (const auto& fa : facets_) ++out[fa[0]], ++in[fa[1]];
    for (const auto& [node, n] : out)
      if (n != 1 || in[node] != 1)
        throw Error(who_ + ": the polygon is not closed at node " + std::to_string(node) +
                    " (each node of a segment must start one segment and end one)");
  }
  // Signed area or volume; its sign tells the facets' orientation.
  double v = 0.0;
  for (const auto& fa : facets_) {
    const Vec3& a = nodes_[fa[0]];
    const Vec3& b = nodes_[fa[1]];
    if (dim_ == 2)
      v += 0.5 * (a[0] * b[1] - a[1] * b[0]);
    else
      v += dot(a, cross(b, nodes_[fa[2]])) / 6.0;
  }
  if (!(std::abs(v) > 0.0))
    throw Error(who_ + ": the surface encloses no " + (dim_ == 2 ? "area" : "volume"));
  orientation_ = v > 0.0 ? 1.0 : -1.0;
  for (int d = 0; d < dim_; ++d) {
    lo_[d] = std::numeric_limits<double>::infinity();
    hi_[d] = -lo_[d];
    for (const Vec3& x : nodes_) lo_[d] = std::min(lo_[d], x[d]), hi_[d] = std::max(hi_[d], x[d]);
  }
  volume_ = std::abs(v);
  // Each facet's apex: the node on its inner side that makes the best
  // spread, nearest simplex (largest height / distance^2 from the centroid).
  apex_.resize(facets_.size());
  for (std::size_t f = 0; f < facets_.size(); ++f) {
    const auto& fa = facets_[f];
    const Vec3& a = nodes_[fa[0]];
    const Vec3& b = nodes_[fa[1]];
    const Vec3& c = dim_ == 3 ? nodes_[fa[2]] : b;
    const Vec3 n = scale(rawNormal(dim_, a, b, c), orientation_);  // outwards
    if (!std::isfinite(n[0] + n[1] + n[2]))
      throw Error(who_ + ": facet " + std::to_string(f) + " is degenerate (zero length or area)");
    Vec3 m = dim_ == 2 ? scale(add(a, b), 0.5) : scale(add(add(a, b), c), 1.0 / 3.0);
    const double size = std::max({norm(sub(b, a)), norm(sub(c, b)), norm(sub(a, c))});
    double best = -1.0;
    std::size_t pick = nodes_.size();
    for (std::size_t q = 0; q < nodes_.size(); ++q) {
      if (q == fa[0] || q == fa[1] || (dim_ == 3 && q == fa[2])) continue;
      const Vec3 r = sub(nodes_[q], m);
      const double h = -dot(r, n);
      if (h <= 1e-6 * size) continue;
      const double score = h / dot(r, r);
      if (score > best) best = score, pick = q;
    }
    if (pick == nodes_.size())
      throw Error(who_ + ": facet " + std::to_string(f) + " has no node on its inner side");
    apex_[f] = pick;
  }
}

bool SurfaceMesh::inside(const Vec3& x) const {
  for (int d = 0; d < dim_; ++d)  // outside the bounding box: out, without the O(facets) sum
    if (x[d] < lo_[d] || x[d] > hi_[d]) return false;
  double w = 0.0;
  for (const auto& fa : facets_) {
    const Vec3 a = sub(nodes_[fa[0]], x), b = sub(nodes_[fa[1]], x);
    if (dim_ == 2) {
      w += std::atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1]);
    } else {
      // Solid angle of the triangle (Van Oosterom & Strackee 1983).
      const Vec3 c = sub(nodes_[fa[2]], x);
      const double la = norm(a), lb = norm(b), lc = norm(c);
      const double num = dot(a, cross(b, c));
      const double den = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
      w += 2.0 * std::atan2(num, den);
    }
  }
  const double full = (dim_ == 2 ? 2.0 : 4.0) * std::numbers::pi;
  return std::abs(w / full) > 0.5;
}

Vec3 SurfaceMesh::nearest(const Vec3& x, std::size_t& facet) const {
  double best = std::numeric_limits<double>::infinity();
  Vec3 out{};
  for (std::size_t f = 0; f < facets_.size(); ++f) {
    const auto& fa = facets_[f];
    const Vec3 q = dim_ == 2 ? closestOnSegment(x, nodes_[fa[0]], nodes_[fa[1]])
                             : closestOnTriangle(x, nodes_[fa[0]], nodes_[fa[1]], nodes_[fa[2]]);
    const Vec3 d = sub(q, x);
    const double dd = dot(d, d);
    if (dd < best) best = dd, out = q, facet = f;
  }
  return out;
}

AffineTie SurfaceMesh::tie(std::size_t facet, const Vec3& x) const {
  const auto& fa = facets_[facet];
  AffineTie t;
  t.count = dim_ + 1;
  for (int j = 0; j < dim_; ++j)
    t.node[static_cast<std::size_t>(j)] = fa[static_cast<std::size_t>(j)];
  const std::size_t last = static_cast<std::size_t>(dim_);
  t.node[last] = apex_[facet];
  // x - x_apex = sum_j w_j (x_j - x_apex), j over the facet's nodes (Cramer).
  const Vec3& o = nodes_[apex_[facet]];
  const Vec3 p = sub(x, o);
  if (dim_ == 2) {
    const Vec3 e0 = sub(nodes_[fa[0]], o), e1 = sub(nodes_[fa[1]], o);
    const double det = e0[0] * e1[1] - e0[1] * e1[0];
    t.weight[0] = (p[0] * e1[1] - p[1] * e1[0]) / det;
    t.weight[1] = (e0[0] * p[1] - e0[1] * p[0]) / det;
    t.weight[2] = 1.0 - t.weight[0] - t.weight[1];
  } else {
    const Vec3 e0 = sub(nodes_[fa[0]], o), e1 = sub(nodes_[fa[1]], o), e2 = sub(nodes_[fa[2]], o);
    const double det = dot(e0, cross(e1, e2));
    t.weight[0] = dot(p, cross(e1, e2)) / det;
    t.weight[1] = dot(e0, cross(p, e2)) / det;
    t.weight[2] = dot(e0, cross(e1, p)) / det;
    t.weight[3] = 1.0 - t.weight[0] - t.weight[1] - t.weight[2];
  }
  return t;
}

FacetLoadTie SurfaceMesh::facetLoadTie(std::size_t facet, const Vec3& x) const {
  const auto& fa = facets_[facet];
  FacetLoadTie t;
  t.count = dim_;
  for (int j = 0; j < dim_; ++j)
    t.node[static_cast<std::size_t>(j)] = fa[static_cast<std::size_t>(j)];
  const Vec3& x0 = nodes_[fa[0]];
  const Vec3 s = sub(x, x0);
  if (dim_ == 2) {
    const Vec3 e = sub(nodes_[fa[1]], x0);
    const double L = std::sqrt(dot(e, e));
    const Vec3 tg = scale(e, 1.0 / L);
    t.n = {-tg[1], tg[0], 0.0};
    t.d = dot(s, t.n);
    const double along = dot(s, tg) / L;  // q = x0 + along e
    t.b = {1.0 - along, along, 0.0};
    // Forces -c n at x0, c n at x1: moment L c (tg x n)_z = Mz.
    t.k = 1.0 / (L * (tg[0] * t.n[1] - tg[1] * t.n[0]));
    return t;
  }
  t.r1 = sub(nodes_[fa[1]], x0);
  t.r2 = sub(nodes_[fa[2]], x0);
  const Vec3 c = cross(t.r1, t.r2);
  t.n = scale(c, 1.0 / std::sqrt(dot(c, c)));
  t.d = dot(s, t.n);
  const Vec3 q = sub(s, scale(t.n, t.d));  // the projection, from x0
  const double a11 = dot(t.r1, t.r1), a12 = dot(t.r1, t.r2), a22 = dot(t.r2, t.r2);
  const double det = a11 * a22 - a12 * a12;
  t.g11 = a22 / det;
  t.g12 = -a12 / det;
  t.g22 = a11 / det;
  const double p1 = dot(t.r1, q), p2 = dot(t.r2, q);
  t.b[1] = t.g11 * p1 + t.g12 * p2;
  t.b[2] = t.g12 * p1 + t.g22 * p2;
  t.b[0] = 1.0 - t.b[1] - t.b[2];
  return t;
}

void SurfaceMesh::addLoad(const FacetLoadTie& t, const Vec3& f, std::vector<Vec3>& nodal) {
  std::array<double, 3> c{};
  const Vec3 M = scale(cross(t.n, f), t.d);  // the couple of moving f to the facet
  if (t.count == 2) {
    c[1] = t.k * M[2];
    c[0] = -c[1];
  } else {
    const Vec3 w = cross(t.n, M);
    const double p1 = dot(t.r1, w), p2 = dot(t.r2, w);
    c[1] = t.g11 * p1 + t.g12 * p2;
    c[2] = t.g12 * p1 + t.g22 * p2;
    c[0] = -c[1] - c[2];
  }
  for (int j = 0; j < t.count; ++j) {
    const std::size_t J = static_cast<std::size_t>(j);
    Vec3& out = nodal[t.node[J]];
    for (int d = 0; d < 3; ++d) out[d] += t.b[J] * f[d] + c[J] * t.n[d];
  }
}

Vec3 SurfaceMesh::apply(const AffineTie& t, const std::vector<Vec3>& field) {
  Vec3 out{};
  for (int j = 0; j < t.count; ++j) {
    const Vec3& v = field[t.node[static_cast<std::size_t>(j)]];
    for (int d = 0; d < 3; ++d) out[d] += t.weight[static_cast<std::size_t>(j)] * v[d];
  }
  return out;
}

void SurfaceMesh::latticePoints(double dp, int layers, std::vector<Vec3>& points,
                                std::vector<Vec3>& ghosts) const {
  const Vec3 &lo = lo_, &hi = hi_;
  std::array<long, 3> n{1, 1, 1};
  for (int d = 0; d < dim_; ++d) n[d] = sph::latticeSites(lo[d], hi[d], dp);
  for (long k = 0; k < n[2]; ++k)
    for (long j = 0; j < n[1]; ++j)
      for (long i = 0; i < n[0]; ++i) {
        const Vec3 x{latticeCoordinate(lo[0], i, dp), latticeCoordinate(lo[1], j, dp),
                     dim_ == 3 ? latticeCoordinate(lo[2], k, dp) : 0.0};
        if (!inside(x)) continue;
        std::size_t f = 0;
        const Vec3 toSurface = sub(nearest(x, f), x);
        if (norm(toSurface) >= layers * dp) continue;
        points.push_back(x);
        ghosts.push_back(scale(toSurface, 2.0));
      }
}

}  // namespace fsi
