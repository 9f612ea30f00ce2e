#pragma once
/// \file StructuralMesh.hpp
/// A user's structural mesh, read to receive the fluid's loads (NodalLoads):
/// a CalculiX/Abaqus `.inp` (its *NODE and *ELEMENT blocks) or a Gmsh
/// `.msh` (format 2.2 or 4.1, ASCII), keeping the file's node numbers, and the
/// boundary surface of its elements.
#include <array>
#include <cstdint>
#include <fsi/SolidMesh.hpp>
#include <iosfwd>
#include <string>
#include <vector>

namespace fsi {

struct StructuralMesh {
  std::string path;
  int dim = 2;
  std::vector<std::int64_t> ids;  ///< node numbers as the file gives them
  std::vector<Vec3> nodes;        ///< z = 0 in 2D
  ElementType type = ElementType::Tri3;
  std::vector<std::size_t> connectivity;  ///< indices into nodes, VTK order (SolidMesh.hpp)
  /// The boundary of the elements: segments (2D) or triangles (3D; quad
  /// faces split in two) of corner nodes, oriented as the elements are.
  std::vector<std::array<std::size_t, 3>> surface;

  std::size_t elementCount() const {
    return connectivity.size() / static_cast<std::size_t>(elementNodes(type));
  }
};

/// Reads the elements of dimension `dim` of a mesh file (by its extension,
/// .inp or .msh), one element type: Tri3/6, Quad4 in 2D (CPS3, CPE3,
/// CPS6, CPE6, CPS4, CPE4[R]); Tet4/10, Hex8 in 3D (C3D4, C3D10,
/// C3D8[R|I]). Throws fsi::Error naming the file and line.
StructuralMesh readStructuralMesh(const std::string& path, int dim);
/// Same, from a stream (the fuzz target's); `path` names the file in the
/// messages and in StructuralMesh::path, and its extension gives the format.
StructuralMesh readStructuralMesh(std::istream& in, const std::string& path, int dim);

/// The mesh as the elastic solver's (no boundary groups).
SolidMesh solidMesh(const StructuralMesh& m);

}  // namespace fsi
