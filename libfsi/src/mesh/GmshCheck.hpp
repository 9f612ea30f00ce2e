#pragma once
/// \file GmshCheck.hpp
/// A check of a Gmsh file before PETSc's DMPlex reads it (readGmshMesh):
/// PETSc 3.18's reader trusts the file, and one cut off inside a section or
/// an element naming a node the file lacks crashes it.
#include <iosfwd>
#include <string>

namespace fsi::detail {

/// Throws fsi::Error "PATH:LINE: error: ..." unless the $Nodes and
/// $Elements sections of a Gmsh 2.2 or 4.1 ASCII file are complete, their
/// counts and numbers whole numbers, each element has its type's nodes and
/// names only nodes the file defines. Other formats (binary, 4.0) and files
/// without $MeshFormat pass: PETSc's reader judges them.
void checkGmsh(std::istream& in, const std::string& path);

}  // namespace fsi::detail
