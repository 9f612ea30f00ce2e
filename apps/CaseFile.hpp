#pragma once
#include <cstdint>
#include <fsi/Coupler.hpp>
#include <fsi/StructuralMesh.hpp>
#include <sph/Params.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>
namespace sphfsi::app {
/// A user error in a case file; what() is the full message, ready to print.
class CaseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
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
};
/// Reads and validates a case file; throws CaseError (also if the file cannot be opened).
Case loadFullCase(const std::string& path);
/// Same, from text; `source` is the name used in messages.
Case parseFullCase(std::string_view text, const std::string& source);
/// The fluid part only (cases without bodies).
sph::CaseParams loadCase(const std::string& path);
sph::CaseParams parseCase(std::string_view text, const std::string& source);
}  // namespace sphfsi::app
