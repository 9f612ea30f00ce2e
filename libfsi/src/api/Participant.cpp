#include <fmt/format.h>
#include <omp.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fsi/Case.hpp>
#include <fsi/Coupler.hpp>
#include <fsi/Driver.hpp>
#include <fsi/Participant.hpp>
#include <fsi/StateBag.hpp>
#include <fstream>
#include <optional>
#include <sph/Error.hpp>
#include <sph/io/WriteGuard.hpp>
#include <unordered_map>

#include "../Relaxation.hpp"
#include "../external/ExternalStructure.hpp"

namespace fsi {

namespace {

enum class Stage { Created, Meshed, Initialized, Finalized };

const char* stageCall(Stage s) {
  switch (s) {
    case Stage::Created:
      return "setInterfaceMesh()";
    case Stage::Meshed:
      return "initialize()";
    default:
      return "";
  }
}

/// Runs f, turning the fluid's and the case reader's errors into fsi::Error.
template <class F>
auto translated(const char* call, F&& f) {
  try {
    return f();
  } catch (const Error&) {
    throw;
  } catch (const sph::Error& e) {
    throw Error(std::string(call) + ": " + e.what());
  } catch (const std::bad_alloc&) {
    throw Error(std::string(call) + ": out of memory");
  }
}

Error inputError(const std::string& what) { return Error(what, Error::Kind::Input); }

}  // namespace

/// The run's lines into <output>/log.txt (when the participant writes
/// output) and, with InterfaceOptions::echo, to stdout.
class LogObserver final : public RunObserver {
 public:
  void open(const std::filesystem::path& file, bool echo) {
    echo_ = echo;
    if (file.empty()) return;
    errno = 0;
    log_.open(file, std::ios::binary | std::ios::trunc);
    if (!log_) sph::io::throwWriteError(file, "cannot open it");
  }
  void line(const std::string& text) override {
    if (log_.is_open()) log_ << text << '\n' << std::flush;
    if (echo_) std::printf("%s\n", text.c_str()), std::fflush(stdout);
  }

 private:
  std::ofstream log_;
  bool echo_ = false;
};

// Hidden: its members are not part of the library's exported API.
struct __attribute__((visibility("hidden"))) Participant::Impl {
  Case cs;
  std::string casePath;  ///< the case file, when made from one (kept in checkpoints)
  InterfaceOptions opt;
  Stage stage = Stage::Created;
  int dim = 2;
  std::optional<SurfaceMesh> mesh;  ///< checked by setInterfaceMesh(), used by initialize()
  LogObserver log;
  std::unique_ptr<Driver> run;  ///< the case's run, the external structure last
  ExternalStructure* ext = nullptr;
  // Implicit coupling.
  bool needWrite = false, needRead = false;
  int iteration = 0;   ///< 0: no window under way
  int iterations = 1;  ///< of the last completed window
  double windowStart = 0.0, windowDt = 0.0;
  Driver::Mark mark;      ///< the run at the window's start
  std::vector<double> x;  ///< the nodes' state the fluid last saw (u, v per node)
  detail::FixedPoint fixedPoint;

  std::size_t nodeCount() const { return mesh ? mesh->nodes().size() : 0; }

  void require(Stage s, const char* call) const {
    if (stage == s) return;
    if (stage == Stage::Finalized)
      throw Error(
          fmt::format("{}: the participant is finalized; no call may follow finalize()", call),
          Error::Kind::Order);
    if (static_cast<int>(stage) < static_cast<int>(s))
      throw Error(fmt::format("{}: call {} first", call, stageCall(stage)), Error::Kind::Order);
    throw Error(fmt::format("{}: too late: {} has been called already", call,
                            s == Stage::Created ? "setInterfaceMesh()" : "initialize()"),
                Error::Kind::Order);
  }

  void checkBuffer(std::size_t size, const char* call, const char* what) const {
    const std::size_t want = nodeCount() * static_cast<std::size_t>(dim);
    if (size != want)
      throw Error(
          fmt::format(
              "{}: the {} buffer holds {} numbers; it must hold {} ({} nodes x {} components)",
              call, what, size, want, nodeCount(), dim),
          Error::Kind::Size);
  }

  void readNodal(std::span<const double> in, std::vector<Vec3>& out, const char* call,
                 const char* what) {
    checkBuffer(in.size(), call, what);
    for (std::size_t i = 0; i < in.size(); ++i)
      if (!std::isfinite(in[i]))
        throw Error(fmt::format("{}: {} of node {} component {} is {} (must be finite)", call, what,
                                i / static_cast<std::size_t>(dim),
                                "xyz"[i % static_cast<std::size_t>(dim)], in[i]),
                    Error::Kind::Value);
    for (std::size_t a = 0; a < out.size(); ++a)
      for (int d = 0; d < dim; ++d) out[a][d] = in[a * static_cast<std::size_t>(dim) + d];
  }

  double endTime() const { return cs.fluid.numerics.end_time; }

  /// The fluid's steps over [t, t + dt] with the external nodes moving
  /// from their state at t to the written one: the run's steps, with their
  /// guards and outputs.
  void window(double dt) {
    const double t1 = run->time() + dt;
    ext->beginWindow(dt);
    // A window of the fluid's own next dt is that one step, as the
    // command's run takes it; a longer one ends on a stop at its end.
    const bool oneStep = dt == run->nextDt();
    while (run->time() < t1) {
      if (!oneStep) run->setStop(t1);
      const double h = run->nextDt();
      if (!(h > 0.0) || !std::isfinite(h) || h < 1e-12 * endTime())
        throw Error(fmt::format(
            "advance(): the fluid became unstable at t = {:.6g} s (dt = {:.3g} s); reduce "
            "numerics.cfl or the spacing, or check the displacements written",
            run->time(), h));
      run->step();
    }
    ext->endWindow();
  }

  /// The external nodes' written state as one vector (u, v per node).
  void written(std::vector<double>& out) const {
    out.clear();
    for (std::size_t a = 0; a < nodeCount(); ++a) {
      for (int d = 0; d < dim; ++d) out.push_back(ext->endDisplacement()[a][d]);
      for (int d = 0; d < dim; ++d) out.push_back(ext->endVelocity()[a][d]);
    }
  }
  void setWritten(const std::vector<double>& in) {
    std::size_t i = 0;
    for (std::size_t a = 0; a < nodeCount(); ++a) {
      for (int d = 0; d < dim; ++d) ext->endDisplacement()[a][d] = in[i++];
      for (int d = 0; d < dim; ++d) ext->endVelocity()[a][d] = in[i++];
    }
  }

  // One iteration of an implicit window: the first runs the window from
  // the written state; each later one tests the state written since
  // against the one the fluid saw (the coupler's loop's test,
  // detail::FixedPoint), and either completes the window or repeats it
  // from its start (the run rolled back, its outputs cut back) with the
  // relaxed state.
  void implicitAdvance(double dt) {
    std::vector<double> xt;
    written(xt);
    if (iteration == 0) {
      windowStart = run->time();
      windowDt = dt;
      run->mark(mark);
      fixedPoint.beginStep();
      x = xt;
      iteration = 1;
      window(dt);
      if (opt.max_iterations <= 1) return complete();
      needRead = true;
      return;
    }
    if (dt != windowDt)
      throw Error(fmt::format("advance(): an iteration of the window from t = {:.9g} s must repeat "
                              "its dt = {:.9g} s (got {:.9g} s)",
                              windowStart, windowDt, dt),
                  Error::Kind::Input);
    // x holds displacements: their reference is zero.
    const std::vector<double> reference(nodeCount() * static_cast<std::size_t>(dim), 0.0);
    bool converged = false;
    if (fixedPoint.finished(iteration, static_cast<std::size_t>(dim), reference, x, xt,
                            converged)) {
      setWritten(x);  // the state the fluid's window ends with
      return complete();
    }
    run->rollback(mark);
    setWritten(x);
    ++iteration;
    window(dt);
    needRead = true;
  }

  void complete() {
    iterations = iteration;
    iteration = 0;
    needRead = false;
    needWrite = true;
    fixedPoint.endStep();
  }
};

Participant::Participant(const std::string& caseFile, const InterfaceOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->cs = translated("Participant", [&] {
    fsi::Case c = fsi::loadFullCase(caseFile);
    try {
      sph::validate(c.fluid);
    } catch (const sph::Error& e) {
      throw Error(caseFile + ": error: " + e.what(), Error::Kind::Input);
    }
    return c;
  });
  impl_->opt = options;
  impl_->dim = impl_->cs.fluid.dimension;
  impl_->casePath = std::filesystem::absolute(caseFile).lexically_normal().string();
}

Participant::Participant(const sph::CaseParams& fluid, const InterfaceOptions& options)
    : impl_(std::make_unique<Impl>()) {
  try {
    sph::validate(fluid);
  } catch (const sph::Error& e) {
    throw Error(std::string("Participant: ") + e.what(), Error::Kind::Input);
  }
  impl_->cs.fluid = fluid;
  impl_->opt = options;
  impl_->dim = fluid.dimension;
}

Participant::~Participant() = default;
Participant::Participant(Participant&&) noexcept = default;
Participant& Participant::operator=(Participant&&) noexcept = default;

int Participant::dimension() const { return impl_->dim; }

void Participant::setInterfaceMesh(std::span<const double> coordinates,
                                   std::span<const std::int64_t> facets,
                                   std::span<const std::int64_t> ids) {
  Impl& m = *impl_;
  const char* call = "setInterfaceMesh()";
  m.require(Stage::Created, call);
  const std::size_t D = static_cast<std::size_t>(m.dim);
  if (coordinates.empty() || coordinates.size() % D != 0)
    throw inputError(
        fmt::format("{}: {} coordinates are not {} per node", call, coordinates.size(), D));
  const std::size_t n = coordinates.size() / D;
  if (facets.empty() || facets.size() % D != 0)
    throw inputError(fmt::format("{}: {} facet entries are not {} per facet ({})", call,
                                 facets.size(), D, D == 2 ? "segments" : "triangles"));
  if (!ids.empty() && ids.size() != n)
    throw inputError(fmt::format("{}: {} ids for {} nodes", call, ids.size(), n));
  std::vector<Vec3> nodes(n, Vec3{});
  for (std::size_t i = 0; i < coordinates.size(); ++i) {
    if (!std::isfinite(coordinates[i]))
      throw Error(fmt::format("{}: coordinate {} of node {} is {} (must be finite)", call,
                              "xyz"[i % D], i / D, coordinates[i]),
                  Error::Kind::Value);
    nodes[i / D][i % D] = coordinates[i];
  }
  std::unordered_map<std::int64_t, std::size_t> index;
  for (std::size_t k = 0; k < ids.size(); ++k)
    if (!index.emplace(ids[k], k).second)
      throw inputError(fmt::format("{}: node id {} is given twice (nodes {} and {})", call, ids[k],
                                   index[ids[k]], k));
  std::vector<std::array<std::size_t, 3>> fa(facets.size() / D);
  for (std::size_t i = 0; i < facets.size(); ++i) {
    const std::int64_t ref = facets[i];
    std::size_t k = 0;
    if (!ids.empty()) {
      const auto it = index.find(ref);
      if (it == index.end())
        throw inputError(
            fmt::format("{}: facet {} names node id {}, which is not among the {} ids given", call,
                        i / D, ref, n));
      k = it->second;
    } else {
      if (ref < 0 || static_cast<std::size_t>(ref) >= n)
        throw inputError(fmt::format(
            "{}: facet {} names node {}, but the nodes are numbered 0 to {} (pass ids for another "
            "numbering)",
            call, i / D, ref, n - 1));
      k = static_cast<std::size_t>(ref);
    }
    fa[i / D][i % D] = k;
  }
  // The closed-surface checks (SurfaceMesh) run here, before initialize().
  try {
    m.mesh.emplace(m.dim, std::move(nodes), std::move(fa),
                   std::string(call) + " '" + m.opt.name + "'");
  } catch (const Error& e) {
    throw inputError(e.what());
  }
  m.stage = Stage::Meshed;
}

void Participant::initialize() {
  Impl& m = *impl_;
  m.require(Stage::Meshed, "initialize()");
  translated("initialize()", [&] {
    const bool implicitSolid =
        std::any_of(m.cs.solids.begin(), m.cs.solids.end(),
                    [](const auto& s) { return s.coupling != Coupling::Explicit; });
    const bool implicitHere = m.opt.coupling != Coupling::Explicit;
    if (implicitHere &&
        (implicitSolid || std::any_of(m.cs.solids.begin(), m.cs.solids.end(),
                                      [](const auto& s) { return s.advance_every > 1; })))
      throw Error(
          "initialize(): implicit coupling of the external structure cannot be combined with the "
          "case's own implicitly coupled or fluid-sub-cycling solids");
    if (m.opt.max_iterations < 1 || !(m.opt.tolerance > 0.0))
      throw Error("initialize(): max_iterations must be >= 1 and tolerance > 0");
    if (m.opt.threads < 0) throw Error("initialize(): threads must be >= 0 (0: OpenMP's default)");
    if (m.opt.threads > 0) omp_set_num_threads(m.opt.threads);
    std::unique_ptr<ExternalStructure> ext;
    try {
      ext = std::make_unique<ExternalStructure>(m.opt.name, *m.mesh, m.cs.fluid.numerics.spacing,
                                                m.opt.layers);
    } catch (const Error& e) {
      throw inputError(std::string("initialize(): ") + e.what());
    }
    m.ext = ext.get();
    std::vector<std::unique_ptr<Structure>> others;
    others.push_back(std::move(ext));
    // The case's run, as sphfsi run has it, but for its checkpoints: the
    // external code's structure is not in them, so the API writes one only
    // when asked (writeCheckpoint()), the code saving its own beside it.
    RunOptions ro;
    ro.output = m.opt.output;
    ro.checkpoint_steps = 0;
    ro.checkpoint_seconds = 0.0;
    ro.case_path = m.casePath;
    if (!ro.output.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(ro.output, ec);
      if (ec)
        throw Error("initialize(): cannot create the output folder " + ro.output.string() + ": " +
                    ec.message());
    }
    m.log.open(ro.output.empty() ? std::filesystem::path() : ro.output / "log.txt", m.opt.echo);
    m.run = std::make_unique<Driver>(m.cs, ro, &m.log, std::move(others));
    m.run->start();
  });
  m.fixedPoint.scheme = m.opt.coupling;
  m.fixedPoint.tolerance = m.opt.tolerance;
  m.fixedPoint.max_iterations = m.opt.max_iterations;
  m.needWrite = m.opt.coupling != Coupling::Explicit;
  m.stage = Stage::Initialized;
}

std::size_t Participant::nodeCount() const {
  if (impl_->stage == Stage::Created) impl_->require(Stage::Meshed, "nodeCount()");
  return impl_->nodeCount();
}

std::size_t Participant::interfaceParticles() const {
  impl_->require(Stage::Initialized, "interfaceParticles()");
  return impl_->ext->referencePoints().size();
}

void Participant::writeDisplacements(std::span<const double> displacements) {
  impl_->require(Stage::Initialized, "writeDisplacements()");
  impl_->readNodal(displacements, impl_->ext->endDisplacement(), "writeDisplacements()",
                   "displacement");
}

void Participant::writeVelocities(std::span<const double> velocities) {
  impl_->require(Stage::Initialized, "writeVelocities()");
  impl_->readNodal(velocities, impl_->ext->endVelocity(), "writeVelocities()", "velocity");
}

void Participant::advance(double dt) {
  Impl& m = *impl_;
  m.require(Stage::Initialized, "advance()");
  const double left = maxTimeStepSize();
  if (!(left > 0.0))
    throw Error(fmt::format("advance(): the coupling has reached the case's end time {:g} s "
                            "(isCouplingOngoing() is "
                            "false); call finalize()",
                            m.endTime()),
                Error::Kind::Order);
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw Error(fmt::format("advance(): dt = {} s; it must be positive and finite", dt),
                Error::Kind::Value);
  if (dt > left * (1.0 + 1e-12))
    throw Error(fmt::format("advance(): dt = {:.9g} s passes the case's end time; at most "
                            "maxTimeStepSize() = {:.9g} s",
                            dt, left),
                Error::Kind::Input);
  if (m.iteration == 0) dt = std::min(dt, left);
  translated("advance()", [&] {
    if (m.opt.coupling == Coupling::Explicit)
      m.window(dt);
    else
      m.implicitAdvance(dt);
  });
}

void Participant::readForces(std::span<double> forces) const {
  const Impl& m = *impl_;
  m.require(Stage::Initialized, "readForces()");
  m.checkBuffer(forces.size(), "readForces()", "force");
  const std::vector<Vec3>& f = m.ext->nodalForces();
  for (std::size_t a = 0; a < f.size(); ++a)
    for (int d = 0; d < m.dim; ++d) forces[a * static_cast<std::size_t>(m.dim) + d] = f[a][d];
}

double Participant::maxTimeStepSize() const {
  impl_->require(Stage::Initialized, "maxTimeStepSize()");
  return std::max(0.0, impl_->endTime() - time());
}

double Participant::fluidTimeStepSize() const {
  impl_->require(Stage::Initialized, "fluidTimeStepSize()");
  if (impl_->iteration > 0) return impl_->windowDt;
  return impl_->run->nextDt();
}

bool Participant::isCouplingOngoing() const {
  impl_->require(Stage::Initialized, "isCouplingOngoing()");
  return time() < impl_->endTime();
}

double Participant::time() const {
  impl_->require(Stage::Initialized, "time()");
  return impl_->iteration > 0 ? impl_->windowStart : impl_->run->time();
}

void Participant::writeCheckpoint(const std::string& path) const {
  const Impl& m = *impl_;
  m.require(Stage::Initialized, "writeCheckpoint()");
  if (m.iteration > 0)
    throw Error("writeCheckpoint(): only between time windows (this one is being iterated)",
                Error::Kind::Order);
  translated("writeCheckpoint()", [&] {
    StateBag bag;
    m.run->capture(bag);
    bag.putInts("participant/counts",
                {static_cast<std::int64_t>(m.nodeCount()), m.dim, m.iterations});
    bag.putReal("participant/aitken_factor", m.fixedPoint.omega);
    detail::saveReuse(m.fixedPoint.iqn, bag, "participant/iqn/");
    writeStateBag(bag, path);
  });
}

void Participant::readCheckpoint(const std::string& path) {
  Impl& m = *impl_;
  m.require(Stage::Initialized, "readCheckpoint()");
  if (m.iteration > 0)
    throw Error("readCheckpoint(): only between time windows (this one is being iterated)",
                Error::Kind::Order);
  translated("readCheckpoint()", [&] {
    const StateBag bag = readStateBag(path);
    const auto& n = bag.integers("participant/counts", 3);
    if (n[0] != static_cast<std::int64_t>(m.nodeCount()) || n[1] != m.dim)
      throw Error(path + ": a checkpoint of " + std::to_string(n[0]) + " interface nodes in " +
                      std::to_string(n[1]) + "D; this participant has " +
                      std::to_string(m.nodeCount()) + " in " + std::to_string(m.dim) + "D",
                  Error::Kind::Input);
    m.run->resume(bag);
    m.iterations = static_cast<int>(n[2]);
    m.fixedPoint.omega = bag.real1("participant/aitken_factor");
    detail::loadReuse(m.fixedPoint.iqn, bag, "participant/iqn/");
    m.needWrite = m.opt.coupling != Coupling::Explicit;
    m.needRead = false;
  });
}

bool Participant::requiresWritingCheckpoint() {
  impl_->require(Stage::Initialized, "requiresWritingCheckpoint()");
  return std::exchange(impl_->needWrite, false);
}

bool Participant::requiresReadingCheckpoint() {
  impl_->require(Stage::Initialized, "requiresReadingCheckpoint()");
  return std::exchange(impl_->needRead, false);
}

int Participant::iterations() const {
  impl_->require(Stage::Initialized, "iterations()");
  return impl_->iterations;
}

void Participant::finalize() {
  Impl& m = *impl_;
  if (m.stage == Stage::Finalized) m.require(Stage::Initialized, "finalize()");
  // The run's end: its last frame and rows, and the summary in the log
  // (as the command ends a run), unless a window is being iterated.
  std::unique_ptr<Driver> run = std::move(m.run);
  m.ext = nullptr;
  m.stage = Stage::Finalized;
  if (run && m.iteration == 0) translated("finalize()", [&] { run->finish(); });
}

}  // namespace fsi
