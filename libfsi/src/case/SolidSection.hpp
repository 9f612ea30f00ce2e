#pragma once
/// \file SolidSection.hpp
/// The case file's [[solid]] sections -> fsi::SolidSpec, meshes included:
/// a Gmsh file that cannot be read, or a group it lacks, is an error at the
/// key that names it.
#include <fsi/ElasticStructure.hpp>
#include <string>
#include <vector>

#include "TomlReader.hpp"

namespace fsi {

/// `names`: the names already taken (the bodies'); the solids' are added.
std::vector<fsi::SolidSpec> readSolids(const Table& top, const std::string& file, int dim,
                                       const sph::CaseParams& fluid,
                                       std::vector<std::string>& names);

}  // namespace fsi
