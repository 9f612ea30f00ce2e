#pragma once
/// \file ExportLoads.hpp
/// The `export-loads` command: a run's nodal load history ([[load_mesh]],
/// loads/<name>_nodal.h5) as a CalculiX input fragment.
#include <filesystem>
#include <string>
#include <vector>

namespace sphfsi::app {

struct ExportOptions {
  std::filesystem::path run;   ///< the run's output folder
  std::filesystem::path mesh;  ///< the structural mesh the history is on
  std::string format = "calculix";
  std::string name;              ///< the [[load_mesh]]; empty: found from the mesh
  double time = -1.0;            ///< >= 0: one instant (plain *CLOAD); else the history
  std::filesystem::path output;  ///< empty: RUN/loads/<name>_calculix.inp
  /// A complete deck instead of a fragment: "static" (a *STATIC step, the
  /// loads of one instant, --time, or the history's end) or "dynamic"
  /// (*DYNAMIC, DIRECT at the history's output interval, its loads as
  /// amplitudes), the loads in <output>_loads.inp beside it; "" the fragment.
  std::string deck;
  std::string material;          ///< deck: "E,nu,rho" [Pa, -, kg/m^3]
  std::vector<std::string> fix;  ///< deck: node sets of the mesh held fixed
  std::string print = "NALL";    ///< deck: the node set whose displacement goes to the .dat
};

/// Writes the fragment (through a temporary file, renamed when complete);
/// throws CaseError naming the file on bad input.
void exportLoads(const ExportOptions& opt);

}  // namespace sphfsi::app
