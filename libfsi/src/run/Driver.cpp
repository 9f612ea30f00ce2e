/// \file Driver.cpp
/// The run's loop: its stops, checkpoints and outputs, step by step.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <fsi/Driver.hpp>
#include <fsi/Structure.hpp>
#include <fsi/Validate.hpp>
#include <sph/io/WriteGuard.hpp>

#include "DriverImpl.hpp"

#ifndef SPHFSI_VERSION
#error "SPHFSI_VERSION must be defined (libfsi/CMakeLists.txt)"
#endif

namespace fsi {

namespace fs = std::filesystem;

std::vector<fs::path> checkpointsIn(const fs::path& dir) {
  std::vector<std::pair<std::int64_t, fs::path>> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("checkpoint_", 0) != 0 || e.path().extension() != ".h5") continue;
    try {
      found.emplace_back(std::stoll(n.substr(11)), e.path());
    } catch (const std::exception&) {
    }
  }
  std::sort(found.begin(), found.end());
  std::vector<fs::path> out;
  for (auto& f : found) out.push_back(f.second);
  return out;
}

fs::path findCheckpoint(const fs::path& path) {
  if (!fs::is_directory(path)) {
    if (!fs::exists(path)) throw CaseError(path.string() + ": error: no such checkpoint");
    return path;
  }
  const std::vector<fs::path> all = checkpointsIn(path / "checkpoints");
  if (all.empty())
    throw CaseError(path.string() + ": error: no checkpoints in " +
                    (path / "checkpoints").string());
  return all.back();
}

namespace run {

namespace {
/// The case, checked whole (fsi::validate: a case made of parameter
/// structs gets the case reader's errors), after its PETSc options and the
/// run's went into PETSc's database (before the structures' solvers are
/// made).
Case checked(const Case& c, const RunOptions& opt) {
  Case out = c;
  const std::vector<std::string> warnings = validate(c);
  if (out.warnings.empty()) out.warnings = warnings;  // a file's keep their line
  if (!c.petsc_options.empty() || !opt.petsc_options.empty())
    insertOptions(c.petsc_options + " " + opt.petsc_options);
  return out;
}
}  // namespace

template <int D>
DriverD<D>::DriverD(const Case& c, const RunOptions& opt, RunObserver& observer,
                    std::vector<std::unique_ptr<Structure>> others)
    : case_(checked(c, opt)),
      opt_(opt),
      observer_(observer),
      coupler_(case_.fluid, case_.bodies, case_.solids, std::move(others)),
      nodal_(coupler_, case_.load_meshes, case_.fluid.numerics.spacing) {
  ckSteps_ = opt.checkpoint_steps >= 0 ? opt.checkpoint_steps : case_.run.checkpoint_steps;
  ckSeconds_ =
      opt.checkpoint_seconds >= 0.0 ? opt.checkpoint_seconds : case_.run.checkpoint_seconds;
  const auto dg = sim().diagnostics();
  mass0_ = dg.fluid_mass;
  dt0_ = sim().nextDt();
  fluid0_ = static_cast<std::int64_t>(dg.fluid_particles);
  nextFrame_ = case_.fluid.output.frame_interval;
  nextProbe_ = case_.fluid.output.probe_interval;
}

template <int D>
void DriverD<D>::saveRecords(StateBag& bag) const {
  bag.putInts("run/counters", {frameCount_, iterationSum_, unconverged_, iterationMax_, fluid0_,
                               warnedSpeed_ ? 1 : 0});
  bag.put("run/clock",
          {nextFrame_, nextProbe_, lastSample_, mass0_, dt0_,
           wallBefore_ +
               (started_ ? std::chrono::duration<double>(Clock::now() - start_).count() : 0.0)});
}

template <int D>
void DriverD<D>::restoreRecords(const StateBag& b) {
  const auto& ints = b.integers("run/counters", 6);
  frameCount_ = ints[0];
  iterationSum_ = ints[1];
  unconverged_ = ints[2];
  iterationMax_ = ints[3];
  fluid0_ = ints[4];
  warnedSpeed_ = ints[5] != 0;
  const auto& reals = b.real("run/clock", 6);
  nextFrame_ = reals[0];
  nextProbe_ = reals[1];
  lastSample_ = reals[2];
  mass0_ = reals[3];
  dt0_ = reals[4];
  wallBefore_ = reals[5];
}

template <int D>
void DriverD<D>::resume(const StateBag& bag) {
  coupler_.resume(bag);
  restoreRecords(bag);
  time0_ = bag.real1("case/time");
  if (!started_) {
    resumed_ = &bag;
    return;
  }
  // After start(): the files just begun give way to the checkpointed run's.
  if (out_) {
    out_.reset();
    out_ = std::make_unique<RunOutputs<D>>(coupler_, case_.fluid, nodal_, opt_.output, &bag);
    out_->restore(bag);
  }
  applyStop();
  capture(good_);
}

template <int D>
void DriverD<D>::applyStop() {
  const double t = sim().time();
  if (!(extraStop_ > t)) extraStop_ = -1.0;
  double stop = case_.fluid.output.frame_interval > 0.0 ? nextFrame_ : -1.0;
  if (extraStop_ > t && (stop <= t || extraStop_ < stop)) stop = extraStop_;
  if (stop > 0.0) coupler_.setStop(stop);
}

template <int D>
void DriverD<D>::setStop(double t) {
  extraStop_ = t;
  applyStop();
}

template <int D>
void DriverD<D>::writeFrame() {
  if (out_) out_->frame();
}

template <int D>
void DriverD<D>::sample() {
  lastSample_ = sim().time();
  if (out_) out_->sample();
}

template <int D>
void DriverD<D>::start() {
  if (started_) throw Error("Driver::start(): the run has started already", Error::Kind::Order);
  reportSetup();
  if (!opt_.output.empty()) {
    out_ = std::make_unique<RunOutputs<D>>(coupler_, case_.fluid, nodal_, opt_.output, resumed_);
    if (!resumed_ && out_->removedFrames() > 0)
      say(fmt::format("output    removed {} frames of an earlier run from {}",
                      out_->removedFrames(), (opt_.output / "frames").string()));
    const fs::path ckDir = opt_.output / "checkpoints";
    std::error_code ec;
    fs::create_directories(ckDir, ec);
    if (ec) throw sph::io::WriteError("cannot create " + ckDir.string() + ": " + ec.message());
    if (!resumed_)  // an earlier run's checkpoints would be restarts of another run
      for (const fs::path& p : checkpointsIn(ckDir)) fs::remove(p, ec);
  }
  if (resumed_) {
    if (out_) out_->restore(*resumed_);
    say(fmt::format("restart   from {} at step {}, t = {:.6g} s; outputs in {} continue from there",
                    resumed_->source, sim().steps(), sim().time(), opt_.output.string()));
  }
  applyStop();
  if (!resumed_) {
    writeFrame();
    sample();
  }
  start_ = Clock::now();
  started_ = true;
  resumed_ = nullptr;
  capture(good_);
  lastReport_ = lastCheckpoint_ = start_;
  lastSteps_ = steps0_ = sim().steps();
}

// What follows a step: the loads' averages, the coupling's counters, the
// rows and frames that fall due, a checkpoint when due or asked for, a
// progress line.
template <int D>
void DriverD<D>::afterStep(double dt) {
  const sph::Simulation<D>& s = sim();
  const double tEnd = endTime();
  const double fEvery = case_.fluid.output.frame_interval;
  const double pEvery = case_.fluid.output.probe_interval;
  if (out_) out_->accumulate(dt);
  iterationSum_ += coupler_.iterations();
  intervalIterations_ += coupler_.iterations();
  ++intervalSteps_;
  iterationMax_ = std::max<std::int64_t>(iterationMax_, coupler_.iterations());
  if (!coupler_.converged()) ++unconverged_;
  if (pEvery == 0.0 || s.time() >= nextProbe_) {
    sample();
    while (pEvery > 0.0 && nextProbe_ <= s.time()) nextProbe_ += pEvery;
  }
  if (fEvery > 0.0 && s.time() >= nextFrame_) {
    if (s.time() < tEnd) writeFrame();
    while (nextFrame_ <= s.time()) nextFrame_ = static_cast<double>(++frameCount_) * fEvery;
  }
  applyStop();
  const auto now = Clock::now();
  const int signal = observer_.stopSignal();
  const bool byTime = ckSeconds_ > 0.0 &&
                      std::chrono::duration<double>(now - lastCheckpoint_).count() >= ckSeconds_;
  const bool bySteps = ckSteps_ > 0 && s.steps() % ckSteps_ == 0;
  if (s.steps() % kGuardEvery == 0 || signal || byTime || bySteps) capture(good_);
  if ((signal || byTime || bySteps) && s.time() < tEnd) {
    std::string saved = "no output folder, no checkpoint written";
    if (out_) {
      const fs::path p = writeBag(good_);
      lastCheckpoint_ = Clock::now();
      saved =
          fmt::format("checkpoint {}; continue with: sphfsi restart {}", p.string(), p.string());
    }
    if (signal)
      throw RunFailure(128 + signal, fmt::format("stopped by {} at step {}, t = {:.6g} s; {}",
                                                 signal == SIGINT ? "SIGINT" : "SIGTERM", s.steps(),
                                                 s.time(), saved));
  }
  if (std::chrono::duration<double>(now - lastReport_).count() >= opt_.progress_seconds)
    reportProgress(now);
}

template <int D>
void DriverD<D>::step() {
  if (!started_) throw Error("Driver::step(): call start() first", Error::Kind::Order);
  const sph::Simulation<D>& s = sim();
  try {
    const double dt = s.nextDt();
    const std::string where = fmt::format("at step {}, t = {:.6g} s", s.steps() + 1, s.time());
    // (the step under way: its number, and the time it started from)
    try {
      coupler_.step();
    } catch (const RunFailure&) {
      throw;
    } catch (const Error& e) {
      // A structure's solver that failed (Newton diverged, an element
      // turned inside out) or any other failure within the step: the run
      // stops with the last good state written.
      const bool solver = e.kind() == Error::Kind::Diverged;
      fail(solver ? kDivergedExit : kRunExit,
           fmt::format("the {} failed {}: {}", solver ? "structure solver" : "step", where,
                       e.what()));
    } catch (const sph::io::WriteError&) {
      throw;
    } catch (const std::bad_alloc&) {
      fail(kRunExit, fmt::format("out of memory {}", where));
    } catch (const std::exception& e) {
      fail(kRunExit, fmt::format("the step failed {}: {}", where, e.what()));
    }
    check();
    try {
      afterStep(dt);
    } catch (const RunFailure&) {
      throw;
    } catch (const sph::io::WriteError&) {
      throw;
    } catch (const std::exception& e) {
      // A failure in what follows the step (an output of a state that is
      // not finite, say): the run stops with the last good state written.
      fail(kRunExit,
           fmt::format("{} (after step {}, t = {:.6g} s)", e.what(), s.steps(), s.time()));
    }
  } catch (const sph::io::WriteError& e) {
    // The disk is full (or the folder read-only): the outputs written so far
    // are whole up to the last checkpoint, which a restart cuts them back to.
    const std::vector<fs::path> all =
        opt_.output.empty() ? std::vector<fs::path>{} : checkpointsIn(opt_.output / "checkpoints");
    throw RunFailure(
        kWriteExit,
        fmt::format("{} (at step {}, t = {:.6g} s). The run stopped; frames and checkpoints "
                    "written before are intact. {}",
                    e.what(), s.steps(), s.time(),
                    all.empty() ? std::string("No checkpoint was written yet: run it again.")
                                : "Once there is space, continue with: sphfsi restart " +
                                      all.back().string()));
  }
}

template <int D>
void DriverD<D>::finish() {
  const double wall = std::chrono::duration<double>(Clock::now() - start_).count();
  try {
    writeFrame();
    if (sim().time() > lastSample_) sample();  // the end state, unless just written
  } catch (const sph::io::WriteError& e) {
    throw RunFailure(kWriteExit, fmt::format("{} (writing the end state)", e.what()));
  }
  reportSummary(wall);
}

template <int D>
void DriverD<D>::capture(StateBag& bag) const {
  bag = StateBag{};
  coupler_.checkpoint(bag);
  if (out_) out_->save(bag);
  saveRecords(bag);
  bag.putText("case/text", opt_.case_text);
  bag.putText("case/path", opt_.case_path);
  bag.putText("case/petsc", opt_.petsc_options);
  bag.putText("case/version", SPHFSI_VERSION);
  bag.putInt("case/dimension", D);
  bag.put("case/time", {sim().time()});
  bag.putInt("case/step", sim().steps());
  bag.putReal("run/max_speed", sim().diagnostics().max_speed);
}

template <int D>
fs::path DriverD<D>::writeCheckpoint() {
  if (opt_.output.empty())
    throw Error("Driver::writeCheckpoint(): the run has no output folder", Error::Kind::Order);
  capture(good_);
  return writeBag(good_);
}

template <int D>
fs::path DriverD<D>::writeBag(const StateBag& bag) {
  const fs::path dir = opt_.output / "checkpoints";
  const fs::path path = dir / fmt::format("checkpoint_{:09d}.h5", bag.int1("case/step"));
  writeStateBag(bag, path.string());
  std::vector<fs::path> all = checkpointsIn(dir);
  std::error_code ec;
  for (std::size_t k = 0; k + static_cast<std::size_t>(case_.run.checkpoints_kept) < all.size();
       ++k)
    if (all[k] != path) fs::remove(all[k], ec);
  return path;
}

template <int D>
void DriverD<D>::mark(Driver::Mark& m) const {
  m.records = StateBag{};
  saveRecords(m.records);
  if (out_) out_->save(m.records);
  auto snap = std::make_shared<typename Coupler<D>::Snapshot>();
  coupler_.save(*snap);
  m.snapshot = std::move(snap);
}

template <int D>
void DriverD<D>::rollback(const Driver::Mark& m) {
  coupler_.restore(*static_cast<const typename Coupler<D>::Snapshot*>(m.snapshot.get()));
  const double wall = wallBefore_;
  restoreRecords(m.records);
  wallBefore_ = wall;
  if (out_) out_->truncate(m.records);
  applyStop();
  capture(good_);
}

template class DriverD<2>;
template class DriverD<3>;

}  // namespace run

// ---- Driver ---------------------------------------------------------------

struct Driver::Impl {
  RunObserver silent;
  int dim = 2;
  std::unique_ptr<run::DriverBase> d;
  void* coupler = nullptr;  ///< Coupler<dim>*
};

Driver::Driver(const Case& c, const RunOptions& opt, RunObserver* observer,
               std::vector<std::unique_ptr<Structure>> others)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.dim = c.fluid.dimension;
  RunObserver& obs = observer ? *observer : I.silent;
  if (I.dim == 2) {
    auto d = std::make_unique<run::DriverD<2>>(c, opt, obs, std::move(others));
    I.coupler = &d->coupler();
    I.d = std::move(d);
  } else if (I.dim == 3) {
    auto d = std::make_unique<run::DriverD<3>>(c, opt, obs, std::move(others));
    I.coupler = &d->coupler();
    I.d = std::move(d);
  } else {
    throw Error("Driver: the case's dimension must be 2 or 3", Error::Kind::Input);
  }
}

Driver::~Driver() = default;

void Driver::resume(const StateBag& bag) { impl_->d->resume(bag); }
void Driver::start() { impl_->d->start(); }
void Driver::report() const { impl_->d->report(); }
void Driver::step() { impl_->d->step(); }
bool Driver::finished() const { return impl_->d->finished(); }
void Driver::finish() { impl_->d->finish(); }
void Driver::run() {
  start();
  while (!finished()) step();
  finish();
}
void Driver::setStop(double t) { impl_->d->setStop(t); }
double Driver::time() const { return impl_->d->time(); }
double Driver::endTime() const { return impl_->d->endTime(); }
double Driver::nextDt() const { return impl_->d->nextDt(); }
std::int64_t Driver::steps() const { return impl_->d->steps(); }
int Driver::dimension() const { return impl_->dim; }
void Driver::capture(StateBag& bag) const { impl_->d->capture(bag); }
std::filesystem::path Driver::writeCheckpoint() { return impl_->d->writeCheckpoint(); }
void Driver::mark(Mark& m) const { impl_->d->mark(m); }
void Driver::rollback(const Mark& m) { impl_->d->rollback(m); }

template <int D>
Coupler<D>& Driver::coupler() {
  if (D != impl_->dim)
    throw Error("Driver::coupler<" + std::to_string(D) + ">(): the case is " +
                std::to_string(impl_->dim) + "D");
  return *static_cast<Coupler<D>*>(impl_->coupler);
}

template <int D>
const Coupler<D>& Driver::coupler() const {
  return const_cast<Driver*>(this)->coupler<D>();
}

template Coupler<2>& Driver::coupler<2>();
template Coupler<3>& Driver::coupler<3>();
template const Coupler<2>& Driver::coupler<2>() const;
template const Coupler<3>& Driver::coupler<3>() const;

}  // namespace fsi
