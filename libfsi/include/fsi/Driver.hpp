#pragma once
/// \file Driver.hpp
/// One run of a case, as `sphfsi run` does it: the coupled problem built
/// from the case, the loop with its stops (frames, probe rows, end time),
/// the failure guards, every output writer, checkpoints and restart. The
/// command, the coupler API (fsi::Participant) and the validation tests all
/// run cases through this class.
///
///     fsi::Driver run(c, {.output = "output/gate"}, &observer);
///     run.start();                      // the first frame and rows
///     while (!run.finished()) run.step();
///     run.finish();                     // the end frame, the summary
///
/// or run.run() for all of it. A failure stops the run with RunFailure
/// (its code() the exit code), after writing a checkpoint of the last good
/// state where the run has an output folder.
///
/// Everything the run reports (the set-up, progress, warnings, the
/// summary) goes to a RunObserver line by line; the command prints them.
#include <cstdint>
#include <filesystem>
#include <fsi/Case.hpp>
#include <fsi/Error.hpp>
#include <fsi/StateBag.hpp>
#include <memory>
#include <string>
#include <vector>

namespace fsi {

class Structure;
template <int D>
class Coupler;

/// Exit codes of a run that stopped early (RunFailure::code()); 128 + the
/// signal's number for a stop requested by RunObserver::stopSignal().
inline constexpr int kRunExit = 3;        ///< the run failed otherwise
inline constexpr int kNonFiniteExit = 4;  ///< a NaN or infinite value
inline constexpr int kLostExit = 5;       ///< fluid left the domain where it may not
inline constexpr int kDtExit = 6;         ///< dt collapsed below its floor
inline constexpr int kDivergedExit = 7;   ///< a structure's solver failed
inline constexpr int kWriteExit = 8;      ///< output could not be written (disk full)

/// A run that stopped before its end: a failure (a checkpoint of the last
/// good state written where possible) or a requested stop (a checkpoint
/// written). what() is the message for the user, code() the exit code.
class RunFailure : public Error {
 public:
  RunFailure(int code, const std::string& what)
      : Error(what, code == kDivergedExit ? Kind::Diverged : Kind::Run), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

struct RunOptions {
  /// The run's folder (frames, CSV and HDF5 series, checkpoints/); empty:
  /// nothing is written (the guards still run).
  std::filesystem::path output;
  std::int64_t checkpoint_steps = -1;  ///< -1: the case's run.checkpoint_steps
  double checkpoint_seconds = -1.0;    ///< -1: the case's run.checkpoint_seconds
  double progress_seconds = 2.0;       ///< wall time between progress lines
  /// Stop after this many steps (a smoke test of a case; 0: run to the
  /// end time). The run then finishes as at its end: the last frame, the
  /// last rows, the summary.
  std::int64_t max_steps = 0;
  /// PETSc options beyond the case's [petsc] (kept in checkpoints).
  std::string petsc_options;
  /// The case file's path and text, kept in every checkpoint (a restart
  /// reads the case from there).
  std::string case_path, case_text;
};

/// What a run says as it goes. The default says nothing and never stops.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  /// One line of the run's log: the set-up ("case      gate (2D)"), a
  /// progress line, a warning ("warning   ..."), the summary.
  virtual void line(const std::string& text) { (void)text; }
  /// Asked after every step: a signal's number (SIGINT, SIGTERM) makes the
  /// run write a checkpoint and stop with RunFailure(128 + it); 0 goes on.
  virtual int stopSignal() { return 0; }
};

/// The checkpoints of a folder (RUN/checkpoints), oldest first (by step).
std::vector<std::filesystem::path> checkpointsIn(const std::filesystem::path& dir);
/// The checkpoint to restart from: `path` itself, or the newest in
/// `path`/checkpoints when it is a run's folder. Throws CaseError.
std::filesystem::path findCheckpoint(const std::filesystem::path& path);

class Driver {
 public:
  /// Builds the coupled problem of a validated case (its fluid, bodies and
  /// solids; `others`, an external code's structures, last) and checks
  /// what can fail on the input (a load mesh that is not its body's).
  /// Writes nothing.
  Driver(const Case& c, const RunOptions& opt, RunObserver* observer = nullptr,
         std::vector<std::unique_ptr<Structure>> others = {});
  ~Driver();
  Driver(const Driver&) = delete;
  Driver& operator=(const Driver&) = delete;

  /// Before start(): continue the run a checkpoint holds (a coupler of the
  /// same case), its outputs cut back to the checkpoint's lengths. After
  /// start() (the API's readCheckpoint): the same, the files just written
  /// replaced by the checkpointed run's.
  void resume(const StateBag& bag);
  /// Reports the set-up (the fluid, each structure and load mesh, the
  /// fluid the structures take the place of, the case's warnings) to the
  /// observer, as start() does first (`sphfsi check`).
  void report() const;
  /// Reports the set-up; opens the outputs and writes the first frame and
  /// rows (or, resumed, continues the run's outputs from the checkpoint).
  void start();
  /// One coupled step and what follows it: the guards, the loads'
  /// averages, the rows and frames that fall due, a checkpoint when due or
  /// asked for, a progress line. Throws RunFailure.
  void step();
  /// The case's end time is reached (or RunOptions::max_steps).
  bool finished() const;
  /// The end frame, the last rows and the summary.
  void finish();
  /// start(), step() to the end, finish().
  void run();

  /// A time the steps must land on besides the frames' and the end (the
  /// end of an external code's time window); kept until reached.
  void setStop(double t);
  double time() const;
  double endTime() const;
  /// The dt the next step takes (after the stops).
  double nextDt() const;
  std::int64_t steps() const;
  int dimension() const;

  /// The whole state between steps: the coupled problem, the outputs'
  /// lengths and the run's counters (a checkpoint's contents).
  void capture(StateBag& bag) const;
  /// Writes capture() into RUN/checkpoints (the newest run.checkpoints_kept
  /// kept) and returns its path; requires an output folder.
  std::filesystem::path writeCheckpoint();

  /// A point to come back to, in memory, between steps: the coupled state
  /// and the outputs (their lengths, the averages under way, the frames
  /// listed). rollback() cuts the files back to it (an external code's
  /// implicit iterations repeat a window from one).
  struct Mark;
  void mark(Mark& m) const;
  void rollback(const Mark& m);

  /// The coupled problem (D = dimension(); a wrong D throws).
  template <int D>
  Coupler<D>& coupler();
  template <int D>
  const Coupler<D>& coupler() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct Driver::Mark {
  StateBag records;                ///< the outputs' lengths and sums, the run's counters
  std::shared_ptr<void> snapshot;  ///< the coupled state (Coupler<D>::Snapshot)
};

}  // namespace fsi
