#pragma once
/// \file DriverImpl.hpp
/// fsi::Driver for one dimension (internal to libfsi): the loop
/// (Driver.cpp), the checks of each finished step (RunChecks.cpp) and what
/// the run reports (RunReport.cpp).
#include <chrono>
#include <cstdint>
#include <fsi/Coupler.hpp>
#include <fsi/Driver.hpp>
#include <memory>
#include <optional>
#include <string>

#include "RunOutputs.hpp"

namespace fsi::run {

using Clock = std::chrono::steady_clock;

/// "1h02m", "3m05s", "42s".
std::string duration(double seconds);

/// The dimension-free face of DriverD, which fsi::Driver forwards to.
struct DriverBase {
  virtual ~DriverBase() = default;
  virtual void resume(const StateBag& bag) = 0;
  virtual void start() = 0;
  virtual void report() const = 0;
  virtual void step() = 0;
  virtual bool finished() const = 0;
  virtual void finish() = 0;
  virtual void setStop(double t) = 0;
  virtual double time() const = 0;
  virtual double endTime() const = 0;
  virtual double nextDt() const = 0;
  virtual std::int64_t steps() const = 0;
  virtual void capture(StateBag& bag) const = 0;
  virtual std::filesystem::path writeCheckpoint() = 0;
  virtual void mark(Driver::Mark& m) const = 0;
  virtual void rollback(const Driver::Mark& m) = 0;
};

template <int D>
class DriverD final : public DriverBase {
 public:
  DriverD(const Case& c, const RunOptions& opt, RunObserver& observer,
          std::vector<std::unique_ptr<Structure>> others);
  void resume(const StateBag& bag) override;
  void start() override;
  void report() const override { reportSetup(); }
  void step() override;
  bool finished() const override {
    return sim().time() >= endTime() ||
           (opt_.max_steps > 0 && sim().steps() - steps0_ >= opt_.max_steps);
  }
  void finish() override;
  void setStop(double t) override;
  double time() const override { return sim().time(); }
  double endTime() const override { return case_.fluid.numerics.end_time; }
  double nextDt() const override { return sim().nextDt(); }
  std::int64_t steps() const override { return sim().steps(); }
  void capture(StateBag& bag) const override;
  std::filesystem::path writeCheckpoint() override;
  void mark(Driver::Mark& m) const override;
  void rollback(const Driver::Mark& m) override;

  Coupler<D>& coupler() { return coupler_; }

 private:
  const sph::Simulation<D>& sim() const { return coupler_.fluid(); }
  void say(const std::string& text) const { observer_.line(text); }
  // RunReport.cpp
  void reportSetup() const;
  void reportProgress(Clock::time_point now);
  void reportSummary(double wall) const;
  /// " (xmax 120, ymin 3)": the fluid lost so far by the face it left through.
  std::string lostFaces() const;
  /// Where a particle left: its face, and the wall or gate nearest to it.
  std::string departedWhere(const sph::LostParticle& p) const;
  // RunChecks.cpp: the checks of a finished step (before its outputs); the
  // first failure found stops the run through fail().
  void check();
  [[noreturn]] void fail(int code, const std::string& what);
  std::string cause(double vmax) const;

  /// The run's counters and clocks into a bag, and back.
  void saveRecords(StateBag& bag) const;
  void restoreRecords(const StateBag& bag);
  void applyStop();
  void afterStep(double dt);
  /// Writes a bag into RUN/checkpoints, keeping the newest run.checkpoints_kept.
  std::filesystem::path writeBag(const StateBag& bag);
  void writeFrame();
  void sample();

  Case case_;
  RunOptions opt_;
  RunObserver& observer_;
  Coupler<D> coupler_;
  NodalOutput<D> nodal_;
  std::unique_ptr<RunOutputs<D>> out_;  ///< null without an output folder
  const StateBag* resumed_ = nullptr;   ///< the checkpoint resumed from (until start())
  bool started_ = false;
  std::int64_t ckSteps_ = 0;
  double ckSeconds_ = 0.0;

  // The run's counters (kept in checkpoints: saveRecords).
  std::int64_t frameCount_ = 1;  ///< frames due so far: the next is at frameCount_ * interval
  double nextFrame_ = 0.0, nextProbe_ = 0.0, lastSample_ = -1.0;
  std::int64_t iterationSum_ = 0, unconverged_ = 0, iterationMax_ = 0;
  std::int64_t fluid0_ = 0;  ///< fluid particles at the start
  double mass0_ = 0.0, dt0_ = 0.0, wallBefore_ = 0.0, time0_ = 0.0;
  bool warnedSpeed_ = false;
  double extraStop_ = -1.0;  ///< setStop()'s, until reached

  // Progress and checkpoints (not kept).
  Clock::time_point start_, lastReport_, lastCheckpoint_;
  std::int64_t lastSteps_ = 0, steps0_ = 0;
  std::int64_t intervalIterations_ = 0, intervalSteps_ = 0;

  /// The last good state: taken every kGuardEvery steps (a copy of the
  /// particles costs about a tenth of a step), written when a step fails.
  static constexpr std::int64_t kGuardEvery = 20;
  StateBag good_;
};

}  // namespace fsi::run
