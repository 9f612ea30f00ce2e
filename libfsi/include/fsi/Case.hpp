#pragma once
/// \file Case.hpp
/// A whole case as parameter structs (the fluid, rigid bodies, elastic
/// solids, load meshes, PETSc options, the run's settings) and the case-file
/// reader that fills them (TOML; the keys, ranges and defaults are the
/// case schema's, CaseSchema.hpp). The command, the coupler API and the
/// tests read cases through these functions.
#include <cstdint>
#include <fsi/Coupler.hpp>
#include <fsi/Error.hpp>
#include <fsi/StructuralMesh.hpp>
#include <sph/Params.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>
namespace fsi {
/// A user error in a case file; what() is the full message, ready to print.
/// An fsi::Error of kind Input: a caller that handles fsi::Error handles it.
class CaseError : public Error {
 public:
  explicit CaseError(const std::string& what) : Error(what, Kind::Input) {}
};
/// A [[load_mesh]]: a structural mesh receiving a body's loads.
struct LoadMeshSpec {
  std::string name;
  std::size_t body = 0;  ///< index into Case::bodies
  fsi::StructuralMesh mesh;
};
/// [run]: checkpoints and the run's guards.
struct RunSpec {
  std::int64_t checkpoint_steps = 0;   ///< 0: not by steps
  double checkpoint_seconds = 1800.0;  ///< wall time; 0: not by time
  int checkpoints_kept = 2;
  double min_dt_ratio = 1e-3;       ///< of the first step's dt
  double max_lost_fraction = 0.01;  ///< of the fluid particles
};
/// A whole case: the fluid, the rigid bodies ([[body]]), the elastic solids
/// ([[solid]]), the load meshes ([[load_mesh]]), PETSc options ([petsc])
/// and the run's settings ([run]).
struct Case {
  sph::CaseParams fluid;
  std::vector<fsi::BodySpec> bodies;
  std::vector<fsi::SolidSpec> solids;
  std::vector<LoadMeshSpec> load_meshes;
  std::string petsc_options;
  RunSpec run;
  /// What the case reader found plausible but suspicious ("FILE:LINE:COL:
  /// warning: key 'K': ..."; fsi::validate's warnings), for `check` and
  /// `run` to print.
  std::vector<std::string> warnings;
};
/// Reads and validates a case file; throws CaseError (also if the file cannot be opened).
Case loadFullCase(const std::string& path);
/// Same, from text; `source` is the name used in messages.
Case parseFullCase(std::string_view text, const std::string& source);
/// The fluid part only (cases without bodies).
sph::CaseParams loadCase(const std::string& path);
sph::CaseParams parseCase(std::string_view text, const std::string& source);
}  // namespace fsi
