#pragma once
/// \file CaseSchemaParts.hpp
/// The case schema's sections, in two files (internal to the reader):
/// CaseSchema.cpp the fluid's (case, fluid, numerics, geometry, probes,
/// output), CaseSchemaStructures.cpp the structures' and the run's (body,
/// solid, load_mesh, run, petsc). The ranges are the libraries' tables.
#include <fsi/CaseSchema.hpp>
#include <fsi/Validate.hpp>
#include <limits>
#include <sph/Params.hpp>
#include <vector>

namespace fsi::schema::parts {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr sph::Range kAny{};
inline constexpr sph::Range kPositive{0.0, kInf, true, false};
inline constexpr sph::Range kNonNegative{0.0, kInf, false, false};
/// The ranges are the libraries' (sph::paramRanges(), fsi::paramRanges()).
inline const sph::Range& lib(std::string_view key) { return sph::paramRange(key); }
inline const sph::Range& fsiRange(std::string_view key) { return fsi::paramRange(key); }

void addFluidSections(std::vector<Section>& s);
void addStructureSections(std::vector<Section>& s);

}  // namespace fsi::schema::parts
