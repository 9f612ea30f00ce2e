#include "Run.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fsi/Coupler.hpp>
#include <fsi/Error.hpp>
#include <fsi/LoadsH5.hpp>
#include <fsi/NodalLoads.hpp>
#include <fsi/SolidFrames.hpp>
#include <fsi/StateBag.hpp>
#include <limits>
#include <memory>
#include <optional>
#include <sph/Error.hpp>
#include <sph/Probes.hpp>
#include <sph/Simulation.hpp>
#include <sph/io/CsvWriter.hpp>
#include <sph/io/FrameWriter.hpp>
#include <sph/io/WriteGuard.hpp>
#include <string_view>

namespace sphfsi::app {
namespace {

using Clock = std::chrono::steady_clock;

std::string duration(double s) {
  if (!std::isfinite(s)) return "?";
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, (t / 60) % 60);
  if (t >= 60) return fmt::format("{}m{:02d}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

const char* kernelName(sph::KernelType k) {
  return k == sph::KernelType::CubicSpline ? "cubic B-spline" : "Wendland C2";
}

template <int D>
void report(const sph::Simulation<D>& sim) {
  const auto& p = sim.params();
  const auto& P = sim.particles();
  const auto dg = sim.diagnostics();
  const auto& dom = sim.domain();
  fmt::print("case      {} ({}D)\n", p.name, D);
  fmt::print("particles {} fluid, {} boundary ({} total)\n", dg.fluid_particles,
             P.size() - dg.fluid_particles, P.size());
  fmt::print("kernel    {}, dp = {:g} m, h = {:g} m ({:g} dp), support 2h\n",
             kernelName(p.numerics.kernel), p.numerics.spacing, sim.h(), p.numerics.h_factor);
  fmt::print(
      "EOS       Murnaghan: rho0 = {:g} kg/m^3, gamma = {:g}, k0 = {:.6g} Pa, c0 = {:.6g} m/s\n",
      sim.eos().rho0, sim.eos().gamma, sim.eos().k0, sim.eos().c0());
  fmt::print(
      "viscosity artificial Q1 = {:g} (quadratic), Q2 = {:g} (linear){}; dynamic {:g} Pa s\n",
      p.fluid.q1, p.fluid.q2,
      p.fluid.boundary_viscosity == 1.0
          ? std::string()
          : fmt::format(", x {:g} between fluid and boundary", p.fluid.boundary_viscosity),
      p.fluid.viscosity);
  if (p.numerics.boundary == sph::BoundaryType::Modified)
    fmt::print("boundary  modified dynamic (mDBC: density from each ghost node)\n");
  else
    fmt::print("boundary  dynamic (density from continuity)\n");
  if (p.numerics.density_diffusion > 0.0)
    fmt::print(
        "diffusion density diffusion delta = {:g} (Molteni-Colagrossi, hydrostatic part "
        "removed)\n",
        p.numerics.density_diffusion);
  fmt::print("Shepard   {}\n", p.numerics.shepard_every > 0
                                   ? fmt::format("every {} steps", p.numerics.shepard_every)
                                   : std::string("off"));
  const auto& L = sim.dtLimits();
  fmt::print(
      "dt        {:.4g} s at start, limited by {} (sound {:.3g}, force {:.3g}, viscous {:.3g}); "
      "CFL {:g}\n",
      L.dt(), L.limiting(), L.sound, L.force, L.viscous, p.numerics.cfl);
  std::string lo, hi;
  for (int d = 0; d < D; ++d) {
    lo += fmt::format("{}{:g}", d ? ", " : "", dom.min[d]);
    hi += fmt::format("{}{:g}", d ? ", " : "", dom.max[d]);
  }
  fmt::print("domain    [{}] .. [{}] m; particles leaving it are removed\n", lo, hi);
  fmt::print("threads   {}\n", omp_get_max_threads());
  std::fflush(stdout);
}

/// The run's appended outputs (CSV and HDF5 histories): created afresh, or
/// on a restart resumed at the length the checkpoint recorded (what a
/// killed run wrote after it is cut off). save() records every file's
/// length in a checkpoint, by its path relative to the run's folder.
class OutputFiles {
 public:
  OutputFiles(std::filesystem::path dir, const fsi::StateBag* resume)
      : dir_(std::move(dir)), resume_(resume) {}
  std::unique_ptr<sph::io::CsvWriter> csv(const std::filesystem::path& path,
                                          const std::vector<std::string>& columns) {
    auto w = resume_
                 ? std::make_unique<sph::io::CsvWriter>(
                       path, columns, static_cast<std::uintmax_t>(resume_->int1(key("csv", path))))
                 : std::make_unique<sph::io::CsvWriter>(path, columns);
    csv_.push_back(w.get());
    return w;
  }
  std::unique_ptr<fsi::LoadsH5> h5(const std::filesystem::path& path,
                                   const std::vector<std::string>& columns) {
    auto w = resume_ ? std::make_unique<fsi::LoadsH5>(
                           path.string(), columns,
                           static_cast<std::uint64_t>(resume_->int1(key("h5", path))))
                     : std::make_unique<fsi::LoadsH5>(path.string(), columns);
    h5_.push_back({w.get(), path});
    return w;
  }
  void save(fsi::StateBag& bag) const {
    for (const sph::io::CsvWriter* w : csv_)
      bag.putInt(key("csv", w->path()), static_cast<std::int64_t>(w->bytes()));
    for (const auto& [w, path] : h5_)
      bag.putInt(key("h5", path), static_cast<std::int64_t>(w->rows()));
  }

 private:
  std::string key(const char* kind, const std::filesystem::path& path) const {
    return std::string("output/") + kind + "/" + path.lexically_relative(dir_).generic_string();
  }
  std::filesystem::path dir_;
  const fsi::StateBag* resume_;
  std::vector<const sph::io::CsvWriter*> csv_;
  std::vector<std::pair<const fsi::LoadsH5*, std::filesystem::path>> h5_;
};

/// Per body: loads/<name>.csv (force and moment on the body, N and N m,
/// world frame, moment about the body's centre of mass; totals, then the
/// pressure and viscous parts; the same in loads/<name>.h5) and
/// loads/<name>_motion.csv (its state). A loads row is the time average
/// over the steps since the previous row (fsi::LoadsAverage), stamped at
/// the middle of that interval; the first row (t = 0) is the initial load.
/// The motion rows are the state at the sample time.
template <int D>
class BodyOutput {
 public:
  BodyOutput(const fsi::Coupler<D>& c, const std::filesystem::path& dir, OutputFiles& files)
      : c_(c) {
    if (c.structureCount() == 0) return;
    std::filesystem::create_directories(dir / "loads");
    std::vector<std::string> cols;
    for (const char* suffix : {"", "_pressure", "_viscous"})
      for (const char* q : {"Fx", "Fy", "Fz", "Mx", "My", "Mz"})
        cols.push_back(std::string(q) + suffix);
    const std::vector<std::string> motion{"x",  "y",  "z",  "qw", "qx", "qy", "qz",
                                          "vx", "vy", "vz", "wx", "wy", "wz"};
    for (std::size_t k = 0; k < c.structureCount(); ++k) {
      const std::string& name = c.structure(k).name();
      loads_.push_back(files.csv(dir / "loads" / (name + ".csv"), cols));
      h5_.push_back(files.h5(dir / "loads" / (name + ".h5"), cols));
      if (k < c.bodyCount())
        motion_.push_back(files.csv(dir / "loads" / (name + "_motion.csv"), motion));
    }
    average_.resize(c.structureCount());
  }
  /// After each coupled step of length dt.
  void accumulate(double dt) {
    for (std::size_t k = 0; k < average_.size(); ++k) average_[k].add(c_.loads(k), dt);
  }
  void sample() {
    for (std::size_t k = 0; k < loads_.size(); ++k) {
      fsi::LoadsAverage& avg = average_[k];
      const bool mean = avg.span() > 0.0;
      const fsi::BodyLoads L = mean ? avg.mean() : c_.loads(k);
      const double t = mean ? c_.time() - 0.5 * avg.span() : c_.time();
      avg.reset();
      std::vector<double> row;
      for (const auto* v : {&L.force, &L.moment, &L.force_pressure, &L.moment_pressure,
                            &L.force_viscous, &L.moment_viscous})
        row.insert(row.end(), v->begin(), v->end());
      loads_[k]->row(t, row);
      h5_[k]->append(t, row);
      if (k >= c_.bodyCount()) continue;
      const fsi::RigidBody& b = c_.body(k);
      std::vector<double> m;
      for (double x : b.position()) m.push_back(x);
      for (double x : b.orientation()) m.push_back(x);
      for (double x : b.velocity()) m.push_back(x);
      for (double x : b.angularVelocity()) m.push_back(x);
      motion_[k]->row(c_.time(), m);
    }
  }
  /// The averages under way (a checkpoint), and back.
  void save(fsi::StateBag& bag) const {
    for (std::size_t k = 0; k < average_.size(); ++k)
      bag.put("run/loads_average/" + std::to_string(k), average_[k].sums());
  }
  void restore(const fsi::StateBag& bag) {
    for (std::size_t k = 0; k < average_.size(); ++k)
      average_[k].setSums(bag.real("run/loads_average/" + std::to_string(k), 19));
  }

 private:
  const fsi::Coupler<D>& c_;
  std::vector<std::unique_ptr<sph::io::CsvWriter>> loads_, motion_;
  std::vector<std::unique_ptr<fsi::LoadsH5>> h5_;
  std::vector<fsi::LoadsAverage> average_;
};

/// Per elastic solid: solids/<name>.csv (its kinetic and strain energy, and
/// each probe's displacement and velocity, at the sample time) and a .vtu
/// frame beside each particle frame, listed in the .pvd as part 1 + k.
template <int D>
class SolidOutput {
 public:
  SolidOutput(const fsi::Coupler<D>& c, const std::filesystem::path& dir, OutputFiles& files)
      : c_(c) {
    if (c.solidCount() > 0) std::filesystem::create_directories(dir / "solids");
    for (std::size_t k = 0; k < c.solidCount(); ++k) {
      const fsi::ElasticStructure& s = c.solid(k);
      std::vector<std::string> cols{"kinetic_energy", "strain_energy"};
      for (const fsi::SolidProbe& p : s.spec().probes)
        for (const char* q : {"ux", "uy", "uz", "vx", "vy", "vz"}) cols.push_back(p.name + "_" + q);
      probes_.push_back(files.csv(dir / "solids" / (s.name() + ".csv"), cols));
    }
  }
  void sample() {
    for (std::size_t k = 0; k < probes_.size(); ++k) {
      const fsi::ElasticStructure& s = c_.solid(k);
      std::vector<double> row{s.solid().kineticEnergy(), s.solid().strainEnergy()};
      for (std::size_t j = 0; j < s.spec().probes.size(); ++j) {
        fsi::Vec3 u, v;
        s.probe(j, u, v);
        row.insert(row.end(), u.begin(), u.end());
        row.insert(row.end(), v.begin(), v.end());
      }
      probes_[k]->row(c_.time(), row);
    }
  }
  /// After frames.write(): the solids' frames of the same time.
  void frame(sph::io::FrameWriter& frames) {
    for (std::size_t k = 0; k < c_.solidCount(); ++k) {
      const fsi::ElasticStructure& s = c_.solid(k);
      const std::string rel =
          fmt::format("frames/{}_{}_{:06d}.vtu", frames.base(), s.name(), frames.frames() - 1);
      fsi::writeSolidFrame(s.solid(), frames.dir() / rel);
      frames.addDataset(c_.time(), static_cast<int>(k + 1), rel);
    }
  }

 private:
  const fsi::Coupler<D>& c_;
  std::vector<std::unique_ptr<sph::io::CsvWriter>> probes_;
};

/// Per [[load_mesh]]: loads/<name>_nodal.csv and .h5, the body's loads as
/// nodal forces on the mesh (fsi::NodalLoads), one row per sample: the
/// mean over the interval since the last, stamped at its middle, like the
/// body's loads file (the first row, t = 0, the initial loads).
template <int D>
class NodalOutput {
 public:
  /// Ties the bodies' particles to the meshes: fails (before anything is
  /// written) when a mesh is not its body's.
  NodalOutput(const fsi::Coupler<D>& c, const std::vector<LoadMeshSpec>& specs, double dp)
      : c_(c), specs_(specs) {
    for (const LoadMeshSpec& s : specs) {
      const fsi::BodySpec& b = c.spec(s.body);
      loads_.emplace_back(s.mesh, c.structure(s.body).referencePoints(), dp, b.layers,
                          "load mesh '" + s.name + "'");
    }
  }
  void open(const std::filesystem::path& dir, OutputFiles& files) {
    for (std::size_t k = 0; k < specs_.size(); ++k) {
      std::vector<std::string> cols{"Fx", "Fy", "Fz", "Mx", "My", "Mz"};
      for (std::size_t a : loads_[k].nodes())
        for (int d = 0; d < D; ++d)
          cols.push_back(fmt::format("n{}_{}", specs_[k].mesh.ids[a], "xyz"[d]));
      const std::string base = specs_[k].name + "_nodal";
      csv_.push_back(files.csv(dir / "loads" / (base + ".csv"), cols));
      h5_.push_back(files.h5(dir / "loads" / (base + ".h5"), cols));
      std::filesystem::path mesh = std::filesystem::absolute(specs_[k].mesh.path);
      std::FILE* f = std::fopen((dir / "loads" / (base + ".mesh")).string().c_str(), "w");
      if (f) {
        fmt::print(f, "{}\n", mesh.lexically_normal().string());
        std::fclose(f);
      }
    }
  }
  const std::vector<fsi::NodalLoads>& loads() const { return loads_; }
  void save(fsi::StateBag& bag) const {
    for (std::size_t k = 0; k < loads_.size(); ++k)
      bag.put("run/nodal_sums/" + std::to_string(k), loads_[k].sums());
  }
  void restore(const fsi::StateBag& bag) {
    for (std::size_t k = 0; k < loads_.size(); ++k)
      loads_[k].setSums(bag.real("run/nodal_sums/" + std::to_string(k)));
  }
  void accumulate(double dt) {
    for (std::size_t k = 0; k < specs_.size(); ++k) add(k, dt);
  }
  void sample() {
    for (std::size_t k = 0; k < specs_.size(); ++k) {
      fsi::NodalLoads& L = loads_[k];
      double t = c_.time() - 0.5 * L.span();
      if (!(L.span() > 0.0)) {  // the initial loads (this mesh's only)
        add(k, 1.0);
        t = c_.time();
      }
      std::vector<double> nodal;
      std::array<double, 6> total{};
      L.mean(nodal, total);
      L.reset();
      std::vector<double> row(total.begin(), total.end());
      row.insert(row.end(), nodal.begin(), nodal.end());
      csv_[k]->row(t, row);
      h5_[k]->append(t, row);
    }
  }

 private:
  void add(std::size_t k, double dt) {
    const std::size_t b = specs_[k].body;
    loads_[k].add(c_.interfaceLoads(b), c_.loads(b), c_.body(b).orientation(), dt);
  }

  const fsi::Coupler<D>& c_;
  const std::vector<LoadMeshSpec>& specs_;
  std::vector<fsi::NodalLoads> loads_;
  std::vector<std::unique_ptr<sph::io::CsvWriter>> csv_;
  std::vector<std::unique_ptr<fsi::LoadsH5>> h5_;
};

const char* materialName(fsi::MaterialParams::Model m) {
  switch (m) {
    case fsi::MaterialParams::Model::NeoHookean:
      return "neo-Hookean";
    case fsi::MaterialParams::Model::StVenantKirchhoff:
      return "St Venant-Kirchhoff";
    default:
      return "linear elastic";
  }
}

const char* couplingName(fsi::SolidSpec::Coupling c) {
  switch (c) {
    case fsi::SolidSpec::Coupling::Aitken:
      return "implicit, Aitken relaxation";
    case fsi::SolidSpec::Coupling::IqnIls:
      return "implicit, IQN-ILS";
    default:
      return "explicit staggered";
  }
}

/// SIGINT and SIGTERM: the signal, taken by the run loop after the step
/// under way (a checkpoint, then a clean stop).
std::atomic<int> gSignal{0};
extern "C" void onSignal(int s) { gSignal.store(s); }

/// Installs onSignal for SIGINT and SIGTERM while it lives.
class SignalGuard {
 public:
  SignalGuard() {
    gSignal.store(0);
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &oldInt_);
    sigaction(SIGTERM, &sa, &oldTerm_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &oldInt_, nullptr);
    sigaction(SIGTERM, &oldTerm_, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  struct sigaction oldInt_ {
  }, oldTerm_{};
};

const char* kindName(std::int32_t k) {
  switch (static_cast<sph::Kind>(k)) {
    case sph::Kind::Fluid:
      return "fluid";
    case sph::Kind::Wall:
      return "wall";
    default:
      return "structure";
  }
}

template <int D>
std::string vec(const std::array<double, D>& x) {
  std::string s = "(";
  for (int d = 0; d < D; ++d) s += fmt::format("{}{:.6g}", d ? ", " : "", x[d]);
  return s + ")";
}

/// The checkpoints of a run's folder, oldest first (by step).
std::vector<std::filesystem::path> checkpointsIn(const std::filesystem::path& dir) {
  std::vector<std::pair<std::int64_t, std::filesystem::path>> found;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("checkpoint_", 0) != 0 || e.path().extension() != ".h5") continue;
    try {
      found.emplace_back(std::stoll(n.substr(11)), e.path());
    } catch (const std::exception&) {
    }
  }
  std::sort(found.begin(), found.end());
  std::vector<std::filesystem::path> out;
  for (auto& f : found) out.push_back(f.second);
  return out;
}

template <int D>
void runD(const Case& cs, const RunOptions& opt) {
  namespace fs = std::filesystem;
  const sph::CaseParams& params = cs.fluid;
  const fsi::StateBag* resume = opt.resume;
  // Everything that can fail on the input happens before anything is written.
  if (!cs.petsc_options.empty() || !opt.petsc_options.empty())
    fsi::insertOptions(cs.petsc_options + " " + opt.petsc_options);
  fsi::Coupler<D> coupler(params, cs.bodies, cs.solids);
  if (resume) coupler.resume(*resume);
  const sph::Simulation<D>& sim = coupler.fluid();
  report(sim);
  for (std::size_t k = 0; k < coupler.bodyCount(); ++k) {
    const auto& b = coupler.body(k).params();
    fmt::print(
        "body      '{}': {} particles, mass {:.6g} kg{}, centre of mass ({:g}, {:g}, {:g}) m\n",
        b.name, coupler.structureParticles(k), b.mass, D == 2 ? "/m" : "", b.position[0],
        b.position[1], b.position[2]);
  }
  for (std::size_t k = 0; k < coupler.solidCount(); ++k) {
    const fsi::ElasticStructure& s = coupler.solid(k);
    const fsi::SolidParams& p = s.solid().params();
    fmt::print(
        "solid     '{}': {} {} elements, {} nodes, {} DOFs; {} E = {:g} Pa, nu = {:g}, rho = {:g} "
        "kg/m^3; {} interface particles; {} coupling; PETSc prefix {}\n",
        s.name(), p.mesh.elementCount(), fsi::elementName(p.mesh.type), p.mesh.nodes.size(),
        s.solid().dofs(), materialName(p.material.model), p.material.youngs_modulus,
        p.material.poisson_ratio, p.material.density,
        coupler.structureParticles(coupler.bodyCount() + k), couplingName(s.spec().coupling),
        s.solid().params().options_prefix);
  }
  NodalOutput<D> nodal(coupler, cs.load_meshes, params.numerics.spacing);
  for (std::size_t k = 0; k < cs.load_meshes.size(); ++k) {
    const LoadMeshSpec& m = cs.load_meshes[k];
    fmt::print("loads     '{}': body '{}''s loads on {} nodes of {} ({} {} elements)\n", m.name,
               cs.bodies[m.body].name, nodal.loads()[k].nodes().size(), m.mesh.path,
               m.mesh.elementCount(), fsi::elementName(m.mesh.type));
  }
  {
    // c0 >= 10 v_max (the EOS's weak compressibility): v_max estimated by
    // the free fall over the fluid's height, sqrt(2 g H).
    const auto g = params.gravityVector();
    const double gn = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const sph::FluidBlock& b : params.fluid_blocks) {
      lo = std::min(lo, b.box.min[D - 1]);
      hi = std::max(hi, b.box.max[D - 1]);
    }
    const double vfall = hi > lo ? std::sqrt(2.0 * gn * (hi - lo)) : 0.0;
    if (vfall > 0.1 * sim.eos().c0())
      fmt::print(
          "warning   c0 = {:.4g} m/s is below 10 x sqrt(2 g H) = {:.4g} m/s, the speed of a fall "
          "over the fluid's height H = {:.4g} m: the weakly compressible assumption needs c0 >= "
          "10 v_max (raise fluid.sound_speed or max_velocity)\n",
          sim.eos().c0(), 10.0 * vfall, hi - lo);
  }
  const RunSpec& run = cs.run;
  const std::int64_t ckSteps =
      opt.checkpoint_steps >= 0 ? opt.checkpoint_steps : run.checkpoint_steps;
  const double ckSeconds =
      opt.checkpoint_seconds >= 0.0 ? opt.checkpoint_seconds : run.checkpoint_seconds;
  std::string every;
  if (ckSteps > 0) every += fmt::format("every {} steps", ckSteps);
  if (ckSeconds > 0.0)
    every += fmt::format("{}every {} of wall time", every.empty() ? "" : ", ", duration(ckSeconds));
  fmt::print("checkpoint {} into {}; SIGINT/SIGTERM write one and stop\n",
             every.empty() ? std::string("only on a stop") : every,
             (opt.output / "checkpoints").string());
  std::fflush(stdout);

  // Output: a restart takes the run's folder as its checkpoint left it.
  std::optional<sph::io::FrameWriter> frames;
  if (resume) {
    frames.emplace(opt.output, params.name, sph::io::FrameWriter::Continue{});
  } else {
    frames.emplace(opt.output, params.name);
    if (frames->removedFrames() > 0)
      fmt::print("output    removed {} frames of an earlier run from {}\n", frames->removedFrames(),
                 (opt.output / "frames").string());
  }
  const fs::path ckDir = opt.output / "checkpoints";
  {
    std::error_code ec;
    fs::create_directories(ckDir, ec);
    if (ec) throw sph::io::WriteError("cannot create " + ckDir.string() + ": " + ec.message());
    if (!resume)  // an earlier run's checkpoints would be restarts of another run
      for (const fs::path& p : checkpointsIn(ckDir)) fs::remove(p, ec);
  }
  OutputFiles files(opt.output, resume);
  const std::vector<std::string> names = sph::probeColumns(params);
  std::unique_ptr<sph::io::CsvWriter> probes;
  if (!names.empty()) probes = files.csv(opt.output / "probes.csv", names);
  std::unique_ptr<sph::io::CsvWriter> energy =
      files.csv(opt.output / "diagnostics.csv",
                {"dt", "kinetic_energy", "fluid_mass", "max_speed", "lost_fluid", "lost_boundary",
                 "boundary_gap", "penetrations"});
  BodyOutput<D> bodies(coupler, opt.output, files);
  SolidOutput<D> solids(coupler, opt.output, files);
  nodal.open(opt.output, files);
  auto writeFrame = [&]() {
    frames->write(sim);
    solids.frame(*frames);
  };
  double lastSample = -1.0;
  auto sample = [&]() {
    lastSample = sim.time();
    bodies.sample();
    solids.sample();
    nodal.sample();
    if (probes) probes->row(sim.time(), sph::evaluateProbes(sim));
    const auto dg = sim.diagnostics();
    energy->row(sim.time(),
                {sim.nextDt(), dg.kinetic_energy, dg.fluid_mass, dg.max_speed,
                 static_cast<double>(sim.lostFluid()), static_cast<double>(dg.lost_boundary),
                 dg.boundary_gap, static_cast<double>(dg.penetrations)});
  };

  const double tEnd = params.numerics.end_time;
  const double fEvery = params.output.frame_interval;
  const double pEvery = params.output.probe_interval;
  // Frames land on multiples of frame_interval (the steps are shortened to
  // end there); probes and loads are sampled at the first step past theirs.
  std::int64_t frameCount = 1;
  double nextFrame = fEvery, nextProbe = pEvery;
  const bool implicit = coupler.scheme() != fsi::SolidSpec::Coupling::Explicit;
  std::int64_t iterationSum = 0, unconverged = 0, intervalIterations = 0, intervalSteps = 0;
  std::int64_t iterationMax = 0;
  double mass0 = sim.diagnostics().fluid_mass, dt0 = sim.nextDt(), wallBefore = 0.0;
  std::int64_t fluid0 = static_cast<std::int64_t>(sim.diagnostics().fluid_particles);
  bool warnedSpeed = false;
  if (resume) {
    const fsi::StateBag& b = *resume;
    const auto& ints = b.integers("run/counters", 6);
    frameCount = ints[0];
    iterationSum = ints[1];
    unconverged = ints[2];
    iterationMax = ints[3];
    fluid0 = ints[4];
    warnedSpeed = ints[5] != 0;
    const auto& reals = b.real("run/clock", 6);
    nextFrame = reals[0];
    nextProbe = reals[1];
    lastSample = reals[2];
    mass0 = reals[3];
    dt0 = reals[4];
    wallBefore = reals[5];
    std::vector<sph::io::FrameWriter::Entry> entries;
    const auto& ft = b.real("run/pvd/t");
    const auto& fp = b.integers("run/pvd/part", ft.size());
    const std::string& fn = b.text("run/pvd/files");
    std::size_t at = 0;
    for (std::size_t k = 0; k < ft.size(); ++k) {
      const std::size_t nl = fn.find('\n', at);
      if (nl == std::string::npos)
        throw fsi::Error(b.source + ": its frame list is damaged", fsi::Error::Kind::Input);
      entries.push_back({ft[k], static_cast<int>(fp[k]), fn.substr(at, nl - at)});
      at = nl + 1;
    }
    frames->resume(std::move(entries), static_cast<std::size_t>(b.int1("run/frames")));
    bodies.restore(b);
    nodal.restore(b);
    fmt::print("restart   from {} at step {}, t = {:.6g} s; outputs in {} continue from there\n",
               b.source, sim.steps(), sim.time(), opt.output.string());
  }
  if (fEvery > 0.0) coupler.setStop(nextFrame);
  if (!resume) {
    writeFrame();
    sample();
  }

  // The whole state between steps, outputs' lengths included: a
  // checkpoint's contents, and the last good state kept in memory.
  const auto start = Clock::now();
  auto capture = [&](fsi::StateBag& bag) {
    bag = fsi::StateBag{};
    coupler.checkpoint(bag);
    files.save(bag);
    bodies.save(bag);
    nodal.save(bag);
    bag.putInts("run/counters",
                {frameCount, iterationSum, unconverged, iterationMax, fluid0, warnedSpeed ? 1 : 0});
    bag.put("run/clock",
            {nextFrame, nextProbe, lastSample, mass0, dt0,
             wallBefore + std::chrono::duration<double>(Clock::now() - start).count()});
    std::vector<double> ft;
    std::vector<std::int64_t> fp;
    std::string fn;
    for (const auto& e : frames->entries()) {
      ft.push_back(e.t);
      fp.push_back(e.part);
      fn += e.file + "\n";
    }
    bag.put("run/pvd/t", std::move(ft));
    bag.putInts("run/pvd/part", std::move(fp));
    bag.putText("run/pvd/files", std::move(fn));
    bag.putInt("run/frames", static_cast<std::int64_t>(frames->frames()));
    bag.putText("case/text", opt.case_text);
    bag.putText("case/path", opt.case_path);
    bag.putText("case/petsc", opt.petsc_options);
    bag.putText("case/version", SPHFSI_VERSION);
    bag.putInt("case/dimension", D);
    bag.put("case/time", {sim.time()});
    bag.putInt("case/step", sim.steps());
    bag.putReal("run/max_speed", sim.diagnostics().max_speed);
  };
  auto writeCheckpoint = [&](const fsi::StateBag& bag) {
    const fs::path path = ckDir / fmt::format("checkpoint_{:09d}.h5", bag.int1("case/step"));
    fsi::writeStateBag(bag, path.string());
    std::vector<fs::path> all = checkpointsIn(ckDir);
    std::error_code ec;
    for (std::size_t k = 0; k + static_cast<std::size_t>(run.checkpoints_kept) < all.size(); ++k)
      if (all[k] != path) fs::remove(all[k], ec);
    return path;
  };
  // The last good state: taken every kGuardEvery steps (a copy of the
  // particles costs about a tenth of a step), written when a step fails.
  constexpr std::int64_t kGuardEvery = 20;
  fsi::StateBag good;
  capture(good);
  auto fail = [&](int code, const std::string& what) {
    std::string saved;
    try {
      saved = fmt::format(
          "\nthe last good state (step {}, t = {:.6g} s) is in {}; after changing the case, "
          "continue with: sphfsi restart {} --case CASE.toml",
          good.int1("case/step"), good.real1("case/time"), writeCheckpoint(good).string(),
          (ckDir / fmt::format("checkpoint_{:09d}.h5", good.int1("case/step"))).string());
    } catch (const std::exception& e) {
      saved = fmt::format("\nno checkpoint of the last good state could be written: {}", e.what());
    }
    throw RunFailure(code, what + saved);
  };

  // Checks of a finished step (before its outputs): the first failure found.
  const double c0 = sim.eos().c0();
  auto check = [&]() {
    const auto& P = sim.particles();
    const std::size_t n = P.size();
    std::size_t bad = n;
    double v2max = 0.0;
    // Raw arrays and no branch, so that the loop vectorises (it runs every
    // step). x - x is zero for a finite x and NaN for an infinite or NaN one.
    const double* __restrict prho = P.rho.data();
    const std::int32_t* __restrict pkind = P.kind.data();
    const double *x0 = P.x[0].data(), *x1 = P.x[1].data(), *x2 = P.x[D - 1].data();
    const double *v0 = P.v[0].data(), *v1 = P.v[1].data(), *v2p = P.v[D - 1].data();
    constexpr auto fluidKind = static_cast<std::int32_t>(sph::Kind::Fluid);
#pragma omp parallel for simd reduction(min : bad) reduction(max : v2max) schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      double z = (prho[i] - prho[i]) + (x0[i] - x0[i]) + (x1[i] - x1[i]) + (v0[i] - v0[i]) +
                 (v1[i] - v1[i]);
      double v2 = 0.0;
      v2 += v0[i] * v0[i];
      v2 += v1[i] * v1[i];
      if constexpr (D == 3) {
        z += (x2[i] - x2[i]) + (v2p[i] - v2p[i]);
        v2 += v2p[i] * v2p[i];
      }
      const std::size_t b = z == 0.0 ? n : i;
      bad = b < bad ? b : bad;
      const double f = pkind[i] == fluidKind ? v2 : 0.0;
      v2max = f > v2max ? f : v2max;
    }
    const double maxSpeed = std::sqrt(v2max);
    auto cause = [&](double vmax) {
      if (vmax > 0.1 * c0)
        return fmt::format(
            "likely cause: c0 = {:.4g} m/s is below 10 x the observed v_max = {:.4g} m/s (the "
            "weakly compressible assumption fails): raise fluid.sound_speed (or max_velocity)",
            c0, vmax);
      return std::string(
          "likely cause: the step is too long for the flow: lower numerics.cfl, or refine "
          "numerics.spacing");
    };
    const std::string where = fmt::format("at step {}, t = {:.6g} s", sim.steps(), sim.time());
    // A particle whose position became NaN leaves the grid: it is removed
    // as lost in the step, and caught here by its record.
    const sph::LostParticle& lost = sim.lastLost();
    bool lostFinite = true;
    for (int d = 0; d < D; ++d)
      lostFinite = lostFinite && std::isfinite(lost.x[d]) && std::isfinite(lost.v[d]);
    if (bad < n || (lost.id >= 0 && lost.t == sim.time() && !lostFinite)) {
      std::array<double, D> x{}, v{};
      std::int64_t id = lost.id;
      std::int32_t kind = lost.kind;
      double rho = std::numeric_limits<double>::quiet_NaN();
      if (bad < n) {
        for (int d = 0; d < D; ++d) x[d] = P.x[d][bad], v[d] = P.v[d][bad];
        id = P.id[bad];
        kind = P.kind[bad];
        rho = P.rho[bad];
      } else {
        for (int d = 0; d < D; ++d) x[d] = lost.x[d], v[d] = lost.v[d];
      }
      fail(kNonFiniteExit,
           fmt::format("a value is not finite {}: {} particle id {} at {} m, velocity {} m/s, "
                       "density {:.6g} kg/m^3; {}",
                       where, kindName(kind), id, vec<D>(x), vec<D>(v), rho,
                       cause(good.real1("run/max_speed"))));
    }
    for (std::size_t k = 0; k < coupler.structureCount(); ++k) {
      const fsi::BodyLoads& L = coupler.loads(k);
      bool ok = true;
      for (int d = 0; d < 3; ++d)
        ok = ok && std::isfinite(L.force[d]) && std::isfinite(L.moment[d]);
      if (k < coupler.bodyCount()) {
        const fsi::RigidBody& b = coupler.body(k);
        for (int d = 0; d < 3; ++d)
          ok = ok && std::isfinite(b.position()[d]) && std::isfinite(b.velocity()[d]);
      } else if (k < coupler.bodyCount() + coupler.solidCount()) {
        const auto& u = coupler.solid(k - coupler.bodyCount()).solid().displacement();
        const auto it =
            std::find_if(u.begin(), u.end(), [](double x) { return !std::isfinite(x); });
        if (ok && it != u.end())
          fail(kNonFiniteExit,
               fmt::format("a value is not finite {}: solid '{}' node {} (0-based) has "
                           "displacement {} ; {}",
                           where, coupler.structure(k).name(), (it - u.begin()) / D, *it,
                           cause(maxSpeed)));
      }
      if (!ok)
        fail(kNonFiniteExit, fmt::format("a value is not finite {}: structure '{}' (its loads or "
                                         "motion); {}",
                                         where, coupler.structure(k).name(), cause(maxSpeed)));
    }
    const double lostFraction = static_cast<double>(sim.lostFluid()) /
                                static_cast<double>(std::max<std::int64_t>(fluid0, 1));
    if (lostFraction > run.max_lost_fraction)
      fail(kLostExit,
           fmt::format("{} fluid particles ({:.3g} % of {}) have left the domain {}, more than "
                       "run.max_lost_fraction = {:g}; the last, id {}, left at {} m with velocity "
                       "{} m/s at t = {:.6g} s. The domain ([domain]) may not hold the flow, or "
                       "the flow blew up; {}",
                       sim.lostFluid(), 100.0 * lostFraction, fluid0, where, run.max_lost_fraction,
                       lost.id, vec<3>(lost.x), vec<3>(lost.v), lost.t, cause(maxSpeed)));
    const double dt = sim.nextDt();
    const sph::DtLimits& L = sim.dtLimits();
    if (!(dt >= run.min_dt_ratio * dt0) && !(sim.time() >= tEnd)) {
      // The particle the limit comes from.
      std::string who;
      std::size_t worst = n;
      double top = -1.0;
      const bool force = std::string_view(L.limiting()) == "force";
      for (std::size_t i = 0; i < n; ++i) {
        if (!P.isFluid(i)) continue;
        double q = 0.0;
        for (int d = 0; d < D; ++d) q += force ? P.a[d][i] * P.a[d][i] : P.v[d][i] * P.v[d][i];
        if (q > top) top = q, worst = i;
      }
      if (worst < n) {
        std::array<double, D> x{};
        for (int d = 0; d < D; ++d) x[d] = P.x[d][worst];
        who = fmt::format("; fluid particle id {} at {} m has the largest {} ({:.4g} {})",
                          P.id[worst], vec<D>(x), force ? "|a|" : "speed", std::sqrt(top),
                          force ? "m/s^2" : "m/s");
      }
      fail(kDtExit,
           fmt::format("dt collapsed {}: the next dt {:.4g} s is below run.min_dt_ratio = {:g} of "
                       "the first step's {:.4g} s, limited by {} (sound {:.3g}, force {:.3g}, "
                       "viscous {:.3g}){}; {}",
                       where, dt, run.min_dt_ratio, dt0, L.limiting(), L.sound, L.force, L.viscous,
                       who, cause(maxSpeed)));
    }
    if (!warnedSpeed && maxSpeed > 0.1 * c0) {
      warnedSpeed = true;
      fmt::print(
          "warning   {}: the fluid's max speed {:.4g} m/s exceeds c0/10 = {:.4g} m/s; density "
          "errors grow as (v/c0)^2 beyond 1 %: raise fluid.sound_speed (c0 >= 10 v_max)\n",
          where, maxSpeed, 0.1 * c0);
      std::fflush(stdout);
    }
  };

  SignalGuard signals;
  auto lastReport = start;
  auto lastCheckpoint = start;
  std::int64_t lastSteps = sim.steps();
  const std::int64_t steps0 = sim.steps();
  const std::size_t n = sim.particles().size();
  try {
    while (sim.time() < tEnd) {
      const double dt = sim.nextDt();
      try {
        coupler.step();
      } catch (const fsi::Error& e) {
        if (e.kind() != fsi::Error::Kind::Diverged) throw;
        fail(kDivergedExit, fmt::format("the structure solver failed at step {}, t = {:.6g} s: {}",
                                        sim.steps(), sim.time(), e.what()));
      }
      check();
      bodies.accumulate(dt);
      nodal.accumulate(dt);
      iterationSum += coupler.iterations();
      intervalIterations += coupler.iterations();
      ++intervalSteps;
      iterationMax = std::max<std::int64_t>(iterationMax, coupler.iterations());
      if (!coupler.converged()) ++unconverged;
      if (pEvery == 0.0 || sim.time() >= nextProbe) {
        sample();
        while (pEvery > 0.0 && nextProbe <= sim.time()) nextProbe += pEvery;
      }
      if (fEvery > 0.0 && sim.time() >= nextFrame) {
        if (sim.time() < tEnd) writeFrame();
        while (nextFrame <= sim.time()) nextFrame = static_cast<double>(++frameCount) * fEvery;
        coupler.setStop(nextFrame);
      }
      const auto now = Clock::now();
      const int signal = gSignal.load();
      const bool byTime = ckSeconds > 0.0 &&
                          std::chrono::duration<double>(now - lastCheckpoint).count() >= ckSeconds;
      const bool bySteps = ckSteps > 0 && sim.steps() % ckSteps == 0;
      if (sim.steps() % kGuardEvery == 0 || signal || byTime || bySteps) capture(good);
      if ((signal || byTime || bySteps) && sim.time() < tEnd) {
        const fs::path p = writeCheckpoint(good);
        lastCheckpoint = Clock::now();
        if (signal) {
          std::fflush(stdout);
          throw RunFailure(
              128 + signal,
              fmt::format("stopped by {} at step {}, t = {:.6g} s; checkpoint {}; continue with: "
                          "sphfsi restart {}",
                          signal == SIGINT ? "SIGINT" : "SIGTERM", sim.steps(), sim.time(),
                          p.string(), p.string()));
        }
      }
      const double since = std::chrono::duration<double>(now - lastReport).count();
      if (since >= opt.progress_seconds) {
        const double elapsed = std::chrono::duration<double>(now - start).count();
        const double rate = static_cast<double>(sim.steps() - lastSteps) / since;
        const double t0 = resume ? resume->real1("case/time") : 0.0;
        const double eta = elapsed * (tEnd - sim.time()) / std::max(sim.time() - t0, 1e-300);
        const auto dg = sim.diagnostics();
        std::string notes;
        if (implicit)
          notes += fmt::format("  {:.1f} coupling iterations/step",
                               static_cast<double>(intervalIterations) /
                                   static_cast<double>(std::max<std::int64_t>(intervalSteps, 1)));
        intervalIterations = intervalSteps = 0;
        if (dg.lost_fluid)
          notes += fmt::format("  ({} fluid particles lost through the domain)", dg.lost_fluid);
        if (dg.penetrations)
          notes += fmt::format("  (penetration in {} steps, nearest {:.2f} dp at t = {:.4f} s)",
                               dg.penetrations, dg.closest_gap / params.numerics.spacing,
                               dg.closest_time);
        fmt::print("t = {:.4f}/{:g} s  dt = {:.3e} s  step {}  {:.0f} steps/s  ETA {}{}\n",
                   sim.time(), tEnd, sim.nextDt(), sim.steps(), rate, duration(eta), notes);
        std::fflush(stdout);
        lastReport = now;
        lastSteps = sim.steps();
      }
    }
  } catch (const sph::io::WriteError& e) {
    // The disk is full (or the folder read-only): the outputs written so far
    // are whole up to the last checkpoint, which a restart cuts them back to.
    const std::vector<fs::path> all = checkpointsIn(ckDir);
    throw RunFailure(
        kWriteExit,
        fmt::format("{} (at step {}, t = {:.6g} s). The run stopped; frames and checkpoints "
                    "written before are intact. {}",
                    e.what(), sim.steps(), sim.time(),
                    all.empty() ? std::string("No checkpoint was written yet: run it again.")
                                : "Once there is space, continue with: sphfsi restart " +
                                      all.back().string()));
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  try {
    writeFrame();
    if (sim.time() > lastSample) sample();  // the end state, unless just written
  } catch (const sph::io::WriteError& e) {
    throw RunFailure(kWriteExit, fmt::format("{} (writing the end state)", e.what()));
  }
  const auto dg = sim.diagnostics();
  const double stepsRun = static_cast<double>(std::max<std::int64_t>(sim.steps() - steps0, 1));
  fmt::print(
      "done      t = {:.6g} s in {} steps{}, wall {:.2f} s, {:.3g} particle-steps/s "
      "({:.3g} us per particle-step)\n",
      sim.time(), sim.steps(),
      resume ? fmt::format(" ({} since the restart)", sim.steps() - steps0) : std::string(), wall,
      static_cast<double>(n) * stepsRun / wall, 1e6 * wall / (static_cast<double>(n) * stepsRun));
  if (coupler.structureCount() > 0)
    fmt::print(
        "coupling  {:.2f} s of the run's {:.2f} s ({:.2f} %): load sums, structure advance, "
        "structure particle motion\n",
        coupler.couplingSeconds(), wall, 100.0 * coupler.couplingSeconds() / wall);
  if (implicit)
    fmt::print(
        "coupling  implicit: {:.2f} sub-iterations per step on average, at most {}; {} steps of {} "
        "stopped at the cap before the tolerance\n",
        static_cast<double>(iterationSum) /
            static_cast<double>(std::max<std::int64_t>(sim.steps(), 1)),
        iterationMax, unconverged, sim.steps());
  fmt::print("fluid     mass {:.9g} kg (change {:.3g}), {} particles lost through the domain\n",
             dg.fluid_mass, dg.fluid_mass - mass0, dg.lost_fluid);
  if (dg.lost_boundary)
    fmt::print("boundary  {} wall, gate or structure particles left the domain and were removed\n",
               dg.lost_boundary);
  if (dg.penetrations)
    fmt::print(
        "warning   penetration: in {} steps a fluid particle came within {:g} dp of a boundary "
        "particle (reached the boundary's surface); nearest {:.3f} dp at t = {:.6g} s. Loads "
        "near then are not to be trusted: refine dp, or raise c0\n",
        dg.penetrations, sph::kPenetrationGap, dg.closest_gap / params.numerics.spacing,
        dg.closest_time);
  else
    fmt::print("boundary  no penetration (nearest fluid-boundary pair never below {:g} dp)\n",
               sph::kPenetrationGap);
  fmt::print("output    {} ({} frames){}\n", frames->collectionPath().string(), frames->frames(),
             probes ? ", probes.csv" : "");
}

template <int D>
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// The phase times between two readings.
sph::StepTimes since(const sph::StepTimes& now, const sph::StepTimes& then) {
  sph::StepTimes d;
  d.order = now.order - then.order;
  d.boundary = now.boundary - then.boundary;
  d.pack = now.pack - then.pack;
  d.density = now.density - then.density;
  d.rates = now.rates - then.rates;
  d.shepard = now.shepard - then.shepard;
  d.integrate = now.integrate - then.integrate;
  return d;
}

/// Times `steps` calls of step() `repeat` times after a warm-up (then
/// calls mark(): the phase clocks' reading before the timed steps); returns
/// the wall seconds of each repetition and, through `coupling`, the
/// coupling seconds within each.
template <class Step, class Mark, class CouplingClock>
std::vector<double> timeSteps(const BenchOptions& opt, Step step, Mark mark,
                              CouplingClock couplingSeconds, std::vector<double>& coupling) {
  for (int k = 0; k < 2; ++k) step();  // warm-up: buffers sized, pages touched
  mark();
  std::vector<double> wall;
  for (int r = 0; r < opt.repeat; ++r) {
    const double c0 = couplingSeconds();
    const auto t0 = Clock::now();
    for (int k = 0; k < opt.steps; ++k) step();
    wall.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    coupling.push_back(couplingSeconds() - c0);
  }
  return wall;
}

/// Cases without bodies or solids time sph::Simulation::step; cases with
/// them time the coupled step (fsi::Coupler::step) and report the share of
/// its wall time spent in the coupling (load sums, structure advance,
/// particle motion), and each solid's bytes per element.
template <int D>
void benchD(Case cs, const BenchOptions& opt) {
  sph::CaseParams& params = cs.fluid;
  const bool bodies = !cs.bodies.empty() || !cs.solids.empty();
  if (bodies && !cs.petsc_options.empty()) fsi::insertOptions(cs.petsc_options);
  std::vector<double> spacings = opt.spacings;
  if (spacings.empty()) spacings.push_back(params.numerics.spacing);
  fmt::print("pair loops: {} (sph::Simulation::instructionSet)\n",
             sph::Simulation<D>::instructionSet());
  std::vector<std::string> phases;  // the phase table's rows
  fmt::print("{:>10} {:>9} {:>9} {:>8} {:>6} {:>12} {:>10} {:>16} {:>11}{}\n", "particles", "fluid",
             "spacing", "threads", "steps", "p-steps/s", "ns/p-step", "ns/fluid-p-step",
             "B/particle", bodies ? fmt::format(" {:>11}", "coupling %") : std::string());
  for (double dp : spacings) {
    params.numerics.spacing = dp;
    for (int th : opt.threads) {
      omp_set_num_threads(th);
      std::unique_ptr<fsi::Coupler<D>> coupler;
      std::unique_ptr<sph::Simulation<D>> alone;
      if (bodies)
        coupler = std::make_unique<fsi::Coupler<D>>(params, cs.bodies, cs.solids);
      else
        alone = std::make_unique<sph::Simulation<D>>(params);
      const sph::Simulation<D>& sim = bodies ? coupler->fluid() : *alone;
      std::vector<double> coupling;
      sph::StepTimes before;
      const std::vector<double> wall = timeSteps(
          opt, [&] { bodies ? coupler->step() : alone->step(); }, [&] { before = sim.stepTimes(); },
          [&] { return bodies ? coupler->couplingSeconds() : 0.0; }, coupling);
      std::vector<double> rates, shares;
      for (std::size_t r = 0; r < wall.size(); ++r) {
        rates.push_back(static_cast<double>(sim.particles().size()) * opt.steps / wall[r]);
        shares.push_back(100.0 * coupling[r] / wall[r]);
      }
      const double rate = median<D>(rates);
      const double np = static_cast<double>(sim.particles().size());
      const double nf = static_cast<double>(sim.diagnostics().fluid_particles);
      fmt::print("{:>10} {:>9} {:>9.4g} {:>8} {:>6} {:>12.4g} {:>10.1f} {:>16.1f} {:>11.0f}{}\n",
                 sim.particles().size(), sim.diagnostics().fluid_particles, dp, th, opt.steps, rate,
                 1e9 / rate, 1e9 / rate * np / nf, static_cast<double>(sim.bytes()) / np,
                 bodies ? fmt::format(" {:>11.2f}", median<D>(shares)) : std::string());
      std::fflush(stdout);
      {
        // Each phase's wall time over all repetitions, per particle-step.
        const sph::StepTimes T = since(sim.stepTimes(), before);
        double wallSum = 0.0, couplingSum = 0.0;
        for (std::size_t r = 0; r < wall.size(); ++r)
          wallSum += wall[r], couplingSum += coupling[r];
        const double per = 1e9 / (np * opt.steps * static_cast<double>(wall.size()));
        std::string row = fmt::format("{:>10} {:>8}", sim.particles().size(), th);
        for (double x : {T.order, T.boundary, T.pack, T.density, T.rates, T.shepard, T.integrate,
                         couplingSum, wallSum - T.total() - couplingSum, wallSum})
          row += fmt::format(" {:>9.1f}", x * per);
        phases.push_back(row);
      }
      if (th == opt.threads.back() && dp == spacings.back())
        for (std::size_t k = 0; coupler && k < coupler->solidCount(); ++k) {
          const fsi::ElasticSolid& so = coupler->solid(k).solid();
          fmt::print("solid '{}': {} {} elements, {} DOFs, {:.0f} bytes per element\n",
                     coupler->solid(k).name(), so.mesh().elementCount(),
                     fsi::elementName(so.mesh().type), so.dofs(), so.bytesPerElement());
        }
    }
  }
  if (bodies)
    fmt::print(
        "coupling %: the share of the step in the coupling (load sums, structure advance "
        "with its Newton solves, particle motion)\n");
  fmt::print("\nns per particle-step in each phase of the step, over all repetitions:\n");
  fmt::print("{:>10} {:>8}", "particles", "threads");
  for (const char* name : {"order", "boundary", "pack", "density", "rates", "shepard", "integrate",
                           "coupling", "other", "step"})
    fmt::print(" {:>9}", name);
  fmt::print("\n");
  for (const std::string& row : phases) fmt::print("{}\n", row);
  fmt::print(
      "order: removing particles that left the domain, sorting by cell; boundary: the mDBC "
      "densities; pack: the fields the pair passes read (the full evaluation's with the "
      "pressure and sound speed); "
      "density, rates, shepard: the pair passes (buffer fills and pair loops) of the continuity "
      "pass, the full evaluation and the Shepard filter; integrate: kicks, drift, density "
      "correction; coupling: the structures' share; other: the rest of the step\n");
}

}  // namespace

void runCase(const Case& c, const RunOptions& opt) {
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  if (c.fluid.dimension == 2)
    runD<2>(c, opt);
  else
    runD<3>(c, opt);
}

std::filesystem::path findCheckpoint(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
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

void benchCase(const Case& c, const BenchOptions& opt) {
  if (opt.threads.empty() || opt.steps < 1 || opt.repeat < 1)
    throw sph::Error("bench: need at least one thread count, step and repetition");
  if (c.fluid.dimension == 2)
    benchD<2>(c, opt);
  else
    benchD<3>(c, opt);
}

}  // namespace sphfsi::app
