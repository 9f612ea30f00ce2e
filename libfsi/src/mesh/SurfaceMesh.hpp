#pragma once
/// \file SurfaceMesh.hpp
/// A closed surface given by its nodes and facets (segments in 2D,
/// triangles in 3D), as an external structural code or a user's structural
/// mesh gives its wetted surface; and the affine maps that tie points near
/// it to its nodes.
///
/// A point p is tied to D + 1 nodes (its nearest facet's D nodes and one
/// more node on the inner side, the facet's apex) with weights w_a summing
/// to 1 such that p = sum_a w_a x_a in the reference configuration. Then
///  - motion: p(t) = sum_a w_a x_a(t) moves rigidly with the nodes under any
///    rigid motion (an affine map), to round-off;
///  - loads: f_a = sum_k w_a(k) f_k keeps the total force (sum w = 1) and
///    the total moment about any point (sum_a w_a x_a = p_k), to round-off.
#include <array>
#include <cstddef>
#include <cstdint>
#include <fsi/Structure.hpp>
#include <string>
#include <vector>

namespace fsi {

/// D + 1 nodes and their weights (2D: the last entry unused in 3D terms).
struct AffineTie {
  std::array<std::size_t, 4> node{};
  std::array<double, 4> weight{};
  int count = 0;
};

/// A point's force onto the nodes of one facet only, its wetted facet: the
/// force moved along the facet's normal to the point's projection q there
/// and shared by q's barycentric weights b, and the couple of that move,
/// (x - q) x f, as forces along the normal summing to zero. Force and
/// moment about any point are kept (to round-off), and no load reaches a
/// node off the facet (a thin plate's dry face). SurfaceMesh::facetLoadTie
/// makes one, addLoad() applies it.
struct FacetLoadTie {
  std::array<std::size_t, 3> node{};
  std::array<double, 3> b{};
  int count = 0;  ///< the facet's nodes: 2 in 2D, 3 in 3D
  Vec3 n{};       ///< the facet's unit normal
  double d = 0;   ///< (x - q) . n
  // The couple's normal forces c_j: 2D, c1 = k Mz, c0 = -c1; 3D, from
  // c1 r1 + c2 r2 = n x M through the inverse Gram matrix of r1, r2.
  double k = 0;
  Vec3 r1{}, r2{};
  double g11 = 0, g12 = 0, g22 = 0;
};

class SurfaceMesh {
 public:
  /// nodes: reference positions (z = 0 in 2D); facets: dim node indices
  /// each. `who` names the mesh in messages. Throws fsi::Error when a facet
  /// names a node out of range, is degenerate, or the surface is not closed
  /// (every edge shared by exactly two facets, in opposite directions).
  SurfaceMesh(int dim, std::vector<Vec3> nodes, std::vector<std::array<std::size_t, 3>> facets,
              std::string who);

  int dim() const { return dim_; }
  const std::vector<Vec3>& nodes() const { return nodes_; }
  std::size_t facetCount() const { return facets_.size(); }
  const std::array<std::size_t, 3>& facet(std::size_t f) const { return facets_[f]; }
  /// The enclosed area (2D, per metre) or volume (3D) [m^2; m^3].
  double volume() const { return volume_; }

  /// Whether x lies inside the closed surface (winding number).
  bool inside(const Vec3& x) const;
  /// The nearest point of the surface to x, and its facet.
  Vec3 nearest(const Vec3& x, std::size_t& facet) const;
  /// The affine tie of x to the nodes of `facet` and its apex.
  AffineTie tie(std::size_t facet, const Vec3& x) const;
  /// sum_a w_a field_a for a field of Vec3 per node.
  static Vec3 apply(const AffineTie& t, const std::vector<Vec3>& field);
  /// The tie of a force at x to the nodes of `facet` (FacetLoadTie).
  FacetLoadTie facetLoadTie(std::size_t facet, const Vec3& x) const;
  /// Adds force f at the tie's point to `nodal` (one Vec3 per node).
  static void addLoad(const FacetLoadTie& t, const Vec3& f, std::vector<Vec3>& nodal);

  /// The lattice sites (spacing dp, aligned with the nodes' bounding box,
  /// at half spacings) inside the surface within `layers` spacings of it,
  /// and each one's mDBC ghost offset (twice the vector to the nearest
  /// point of the surface), x fastest.
  void latticePoints(double dp, int layers, std::vector<Vec3>& points,
                     std::vector<Vec3>& ghosts) const;

 private:
  int dim_;
  std::vector<Vec3> nodes_;
  std::vector<std::array<std::size_t, 3>> facets_;
  std::vector<std::size_t> apex_;  ///< per facet
  double volume_ = 0.0;
  double orientation_ = 1.0;  ///< +1: facets' normals point outwards, -1: inwards
  Vec3 lo_{}, hi_{};          ///< the nodes' bounding box
  std::string who_;
};

}  // namespace fsi
