#pragma once
/// \file ExportLoads.hpp
/// The `export-loads` command: a run's nodal load history ([[load_mesh]],
/// loads/<name>_nodal.h5) as a CalculiX input fragment.
#include <filesystem>
#include <string>

namespace sphfsi::app {

struct ExportOptions {
  std::filesystem::path run;   ///< the run's output folder
  std::filesystem::path mesh;  ///< the structural mesh the history is on
  std::string format = "calculix";
  std::string name;              ///< the [[load_mesh]]; empty: found from the mesh
  double time = -1.0;            ///< >= 0: one instant (plain *CLOAD); else the history
  std::filesystem::path output;  ///< empty: RUN/loads/<name>_calculix.inp
};

/// Writes the fragment (through a temporary file, renamed when complete);
/// throws CaseError naming the file on bad input.
void exportLoads(const ExportOptions& opt);

}  // namespace sphfsi::app
