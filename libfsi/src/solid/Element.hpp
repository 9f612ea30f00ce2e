#pragma once
// Lagrange elements on their reference cells: shape functions, their
// derivatives, quadrature rules and the inverse map, for the element types
// of SolidMesh.hpp (VTK node order). Internal to libfsi.
#include <Eigen/Dense>
#include <array>
#include <fsi/SolidMesh.hpp>
#include <vector>

namespace fsi::fe {

constexpr int kMaxNodes = 27;

/// Shape functions and their reference derivatives at one point.
struct ShapeValues {
  int n = 0;    ///< nodes
  int dim = 0;  ///< reference dimension
  std::array<double, kMaxNodes> N{};
  std::array<std::array<double, 3>, kMaxNodes> dN{};  ///< dN_a / dxi_j
};

/// Shape functions of element type t at reference point xi.
void shape(ElementType t, const Vec3& xi, ShapeValues& out);

/// Reference coordinates of the element's nodes.
const std::vector<Vec3>& referenceNodes(ElementType t);

struct QuadraturePoint {
  Vec3 xi;
  double weight;
};
/// A rule exact for polynomials of total degree 2*order+2 on the cell
/// (mass matrices of quadratic elements included): tensor Gauss-Legendre on
/// quadrilaterals and hexahedra, collapsed (Duffy) Gauss on simplices.
const std::vector<QuadraturePoint>& quadrature(ElementType t);

/// Whether xi lies in the reference cell, within tol.
bool insideReference(ElementType t, const Vec3& xi, double tol);

/// The reference point of element `nodes` (dim coordinates used) that maps
/// to x, by Newton on the isoparametric map; returns false when Newton
/// fails to converge. Exact for straight-sided elements up to round-off.
bool inverseMap(ElementType t, const std::vector<Vec3>& nodes, const Vec3& x, Vec3& xi);

/// The first element of m holding reference point x (within 1e-9 of its
/// reference cell) and x's reference coordinates there; false if none.
bool locate(const SolidMesh& m, const Vec3& x, std::size_t& e, Vec3& xi);

/// Isoparametric image sum_a N_a(xi) X_a.
Vec3 mapPoint(ElementType t, const std::vector<Vec3>& nodes, const Vec3& xi);

/// A point on a boundary facet in the reference configuration and its
/// area weight [m; m^2 in 3D].
struct FacetPoint {
  Vec3 x;
  double weight;
};
/// A rule on a (flat) facet exact for polynomials of the given degree
/// along it: Gauss on a segment, collapsed Gauss on a triangle, a
/// quadrilateral as two triangles.
std::vector<FacetPoint> facetQuadrature(const SolidMesh& m, const Facet& f, int degree);

}  // namespace fsi::fe
