#pragma once
/// \file SolidMesh.hpp
/// The finite-element mesh of an elastic solid: nodes, elements of one
/// type, and named boundary groups (a Gmsh physical group, or a side of a
/// generated plate or box).
///
/// Element node order is VTK's (so frames need no permutation):
///  - Tri3 / Tri6: corners 0-2 counter-clockwise, then edge midpoints
///    01, 12, 20.
///  - Quad4 / Quad9: corners 0-3 counter-clockwise, edge midpoints 01, 12,
///    23, 30, centre (VTK_BIQUADRATIC_QUAD).
///  - Tet4 / Tet10: corners 0-3 (positive volume), edge midpoints 01, 12,
///    20, 03, 13, 23.
///  - Hex8 / Hex27: corners 0-3 bottom counter-clockwise, 4-7 top, edge
///    midpoints 01, 12, 23, 30, 45, 56, 67, 74, 04, 15, 26, 37, face
///    centres x-, x+, y-, y+, z-, z+, centre (VTK_TRIQUADRATIC_HEXAHEDRON).
/// Quadratic elements here are straight-sided: their midside nodes sit at
/// the middle of their edge in the reference configuration.
#include <array>
#include <cstddef>
#include <fsi/Structure.hpp>
#include <map>
#include <string>
#include <vector>

namespace fsi {

enum class ElementType { Tri3, Tri6, Quad4, Quad9, Tet4, Tet10, Hex8, Hex27 };

int elementDim(ElementType t);
int elementNodes(ElementType t);
int elementOrder(ElementType t);
/// The VTK cell type number of the element.
int vtkCellType(ElementType t);
const char* elementName(ElementType t);

/// A boundary facet: a side of element `element`, given by its corner
/// nodes (2 in 2D; 3 or 4 in 3D, ordered around the facet).
struct Facet {
  std::size_t element = 0;
  std::vector<std::size_t> corners;
};

struct SolidMesh {
  int dim = 2;
  ElementType type = ElementType::Quad9;
  std::vector<Vec3> nodes;                           ///< reference positions [m]; z = 0 in 2D
  std::vector<std::size_t> connectivity;             ///< elements' nodes, elementNodes(type) each
  std::map<std::string, std::vector<Facet>> groups;  ///< named boundary groups

  std::size_t elementCount() const {
    return connectivity.size() / static_cast<std::size_t>(elementNodes(type));
  }
  const std::size_t* element(std::size_t e) const {
    return connectivity.data() + e * static_cast<std::size_t>(elementNodes(type));
  }
  /// The nodes of a group's facets (midside nodes included), sorted, once each.
  std::vector<std::size_t> groupNodes(const std::string& group) const;
  /// Names of the groups, comma-separated (for error messages).
  std::string groupList() const;
};

/// A rectangle [lo, hi] (2D) split into nx x ny elements of order 1 or 2
/// (Quad4 / Quad9). Groups: xmin, xmax, ymin, ymax.
SolidMesh plateMesh(const Vec3& lo, const Vec3& hi, int nx, int ny, int order);
/// A box [lo, hi] split into nx x ny x nz Hex8 / Hex27 elements. Groups:
/// xmin, xmax, ymin, ymax, zmin, zmax.
SolidMesh boxMesh(const Vec3& lo, const Vec3& hi, int nx, int ny, int nz, int order);

/// Whether reference point x lies in an element of the mesh (within 1e-9
/// of its reference cell).
bool pointInMesh(const SolidMesh& m, const Vec3& x);

/// Reads a Gmsh .msh file through PETSc DMPlex: triangles (2D, z = 0) or
/// tetrahedra (3D), raised to order 2 by midside nodes when order == 2.
/// The physical groups of dimension dim-1 become groups under their names
/// (or "<tag>" when unnamed). Throws fsi::Error naming the file when it
/// cannot be read or holds no elements of the dimension, and naming the
/// file and line when its nodes or elements are malformed (checked before
/// PETSc reads it: PETSc 3.18 crashes on some).
SolidMesh readGmshMesh(const std::string& path, int dim, int order);

}  // namespace fsi
