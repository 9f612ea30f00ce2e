#pragma once
/// \file Run.hpp
/// The `run` and `bench` commands of sphfsi.
#include <cstdint>
#include <filesystem>
#include <fsi/Case.hpp>
#include <fsi/StateBag.hpp>
#include <sph/Params.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace sphfsi::app {

using fsi::Case;
using fsi::CaseError;
using fsi::LoadMeshSpec;
using fsi::RunSpec;

struct RunOptions {
  std::filesystem::path output;        ///< output directory
  int threads = 0;                     ///< 0 = OpenMP default
  double progress_seconds = 2.0;       ///< wall time between progress lines
  std::string petsc_options;           ///< extra PETSc options, e.g. "-structure_ts_type rk"
  std::int64_t checkpoint_steps = -1;  ///< -1: the case's run.checkpoint_steps
  double checkpoint_seconds = -1.0;    ///< -1: the case's run.checkpoint_seconds
  /// The case file's path and text, kept in every checkpoint (a restart
  /// reads the case from there).
  std::string case_path, case_text;
  /// Continue from this checkpoint (sphfsi restart): output is its run's folder.
  const fsi::StateBag* resume = nullptr;
};

/// Exit codes of a run that stopped early (RunFailure::code); 128 + the
/// signal's number for SIGINT and SIGTERM.
inline constexpr int kNonFiniteExit = 4;  ///< a NaN or infinite value
inline constexpr int kLostExit = 5;       ///< particles left the domain
inline constexpr int kDtExit = 6;         ///< dt collapsed below its floor
inline constexpr int kDivergedExit = 7;   ///< a structure's Newton solve diverged
inline constexpr int kWriteExit = 8;      ///< output could not be written (disk full)

/// A run that stopped before its end: a failure (a checkpoint of the last
/// good state written where possible) or a signal (a checkpoint written).
/// what() is the message for the user; code() the exit code.
class RunFailure : public std::runtime_error {
 public:
  RunFailure(int code, const std::string& what) : std::runtime_error(what), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

/// Runs a validated case (fluid, bodies, solids) to its end time, or from
/// a checkpoint (opt.resume) on; throws RunFailure when it stops early,
/// sph::Error or fsi::Error on other failures.
void runCase(const Case& c, const RunOptions& opt);

/// The checkpoint to restart from: `path` itself, or the newest in
/// `path`/checkpoints when it is a run's folder. Throws CaseError.
std::filesystem::path findCheckpoint(const std::filesystem::path& path);

struct BenchOptions {
  int steps = 20;  ///< timed steps per repetition
  int repeat = 3;  ///< repetitions (the median is reported)
  std::vector<int> threads{1, 2};
  std::vector<double> spacings;  ///< empty: the case's own spacing
};

/// Times the solver's step on the case: particle-steps per second and bytes
/// per particle, for each spacing and thread count (medians over the
/// repetitions). With bodies, the coupled step is timed and the median
/// share of its wall time spent in the coupling is reported too.
void benchCase(const Case& c, const BenchOptions& opt);

}  // namespace sphfsi::app
