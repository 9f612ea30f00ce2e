#include "Run.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fsi/Coupler.hpp>
#include <fsi/Error.hpp>
#include <fsi/LoadsH5.hpp>
#include <fsi/NodalLoads.hpp>
#include <fsi/SolidFrames.hpp>
#include <memory>
#include <sph/Error.hpp>
#include <sph/Probes.hpp>
#include <sph/Simulation.hpp>
#include <sph/io/CsvWriter.hpp>
#include <sph/io/FrameWriter.hpp>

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
  BodyOutput(const fsi::Coupler<D>& c, const std::filesystem::path& dir) : c_(c) {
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
      loads_.push_back(std::make_unique<sph::io::CsvWriter>(dir / "loads" / (name + ".csv"), cols));
      h5_.push_back(
          std::make_unique<fsi::LoadsH5>((dir / "loads" / (name + ".h5")).string(), cols));
      if (k < c.bodyCount())
        motion_.push_back(
            std::make_unique<sph::io::CsvWriter>(dir / "loads" / (name + "_motion.csv"), motion));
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
  SolidOutput(const fsi::Coupler<D>& c, const std::filesystem::path& dir) : c_(c) {
    if (c.solidCount() > 0) std::filesystem::create_directories(dir / "solids");
    for (std::size_t k = 0; k < c.solidCount(); ++k) {
      const fsi::ElasticStructure& s = c.solid(k);
      std::vector<std::string> cols{"kinetic_energy", "strain_energy"};
      for (const fsi::SolidProbe& p : s.spec().probes)
        for (const char* q : {"ux", "uy", "uz", "vx", "vy", "vz"}) cols.push_back(p.name + "_" + q);
      probes_.push_back(
          std::make_unique<sph::io::CsvWriter>(dir / "solids" / (s.name() + ".csv"), cols));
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
  void open(const std::filesystem::path& dir) {
    for (std::size_t k = 0; k < specs_.size(); ++k) {
      std::vector<std::string> cols{"Fx", "Fy", "Fz", "Mx", "My", "Mz"};
      for (std::size_t a : loads_[k].nodes())
        for (int d = 0; d < D; ++d)
          cols.push_back(fmt::format("n{}_{}", specs_[k].mesh.ids[a], "xyz"[d]));
      const std::string base = specs_[k].name + "_nodal";
      csv_.push_back(std::make_unique<sph::io::CsvWriter>(dir / "loads" / (base + ".csv"), cols));
      h5_.push_back(
          std::make_unique<fsi::LoadsH5>((dir / "loads" / (base + ".h5")).string(), cols));
      std::filesystem::path mesh = std::filesystem::absolute(specs_[k].mesh.path);
      std::FILE* f = std::fopen((dir / "loads" / (base + ".mesh")).string().c_str(), "w");
      if (f) {
        fmt::print(f, "{}\n", mesh.lexically_normal().string());
        std::fclose(f);
      }
    }
  }
  const std::vector<fsi::NodalLoads>& loads() const { return loads_; }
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

template <int D>
void runD(const Case& cs, const RunOptions& opt) {
  const sph::CaseParams& params = cs.fluid;
  // Everything that can fail on the input happens before anything is written.
  if (!cs.petsc_options.empty() || !opt.petsc_options.empty())
    fsi::insertOptions(cs.petsc_options + " " + opt.petsc_options);
  fsi::Coupler<D> coupler(params, cs.bodies, cs.solids);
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
  std::fflush(stdout);
  const double mass0 = sim.diagnostics().fluid_mass;

  sph::io::FrameWriter frames(opt.output, params.name);
  if (frames.removedFrames() > 0)
    fmt::print("output    removed {} frames of an earlier run from {}\n", frames.removedFrames(),
               (opt.output / "frames").string());
  const std::vector<std::string> names = sph::probeColumns(params);
  std::unique_ptr<sph::io::CsvWriter> probes;
  if (!names.empty())
    probes = std::make_unique<sph::io::CsvWriter>(opt.output / "probes.csv", names);
  sph::io::CsvWriter energy(opt.output / "diagnostics.csv",
                            {"dt", "kinetic_energy", "fluid_mass", "max_speed", "lost_fluid",
                             "lost_boundary", "boundary_gap", "penetrations"});
  BodyOutput<D> bodies(coupler, opt.output);
  SolidOutput<D> solids(coupler, opt.output);
  nodal.open(opt.output);
  auto writeFrame = [&]() {
    frames.write(sim);
    solids.frame(frames);
  };
  double lastSample = -1.0;
  auto sample = [&]() {
    lastSample = sim.time();
    bodies.sample();
    solids.sample();
    nodal.sample();
    if (probes) probes->row(sim.time(), sph::evaluateProbes(sim));
    const auto dg = sim.diagnostics();
    energy.row(sim.time(),
               {sim.nextDt(), dg.kinetic_energy, dg.fluid_mass, dg.max_speed,
                static_cast<double>(dg.lost_fluid), static_cast<double>(dg.lost_boundary),
                dg.boundary_gap, static_cast<double>(dg.penetrations)});
  };

  const double tEnd = params.numerics.end_time;
  const double fEvery = params.output.frame_interval;
  const double pEvery = params.output.probe_interval;
  // Frames land on multiples of frame_interval (the steps are shortened to
  // end there); probes and loads are sampled at the first step past theirs.
  std::int64_t frameCount = 1;
  double nextFrame = fEvery, nextProbe = pEvery;
  if (fEvery > 0.0) coupler.setStop(nextFrame);
  writeFrame();
  sample();

  const auto start = Clock::now();
  auto lastReport = start;
  std::int64_t lastSteps = 0;
  const std::size_t n = sim.particles().size();
  const bool implicit = coupler.scheme() != fsi::SolidSpec::Coupling::Explicit;
  std::int64_t iterationSum = 0, unconverged = 0, intervalIterations = 0, intervalSteps = 0;
  int iterationMax = 0;
  while (sim.time() < tEnd) {
    const double dt = sim.nextDt();
    if (!(dt > 0.0) || !std::isfinite(dt) || dt < 1e-12 * tEnd)
      throw sph::Error(fmt::format(
          "the simulation became unstable at t = {:.6g} s (dt = {:.3g} s); reduce numerics.cfl or "
          "the spacing, or raise fluid.q1/q2",
          sim.time(), dt));
    coupler.step();
    bodies.accumulate(dt);
    nodal.accumulate(dt);
    iterationSum += coupler.iterations();
    intervalIterations += coupler.iterations();
    ++intervalSteps;
    iterationMax = std::max(iterationMax, coupler.iterations());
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
    const double since = std::chrono::duration<double>(now - lastReport).count();
    if (since >= opt.progress_seconds) {
      const double elapsed = std::chrono::duration<double>(now - start).count();
      const double rate = static_cast<double>(sim.steps() - lastSteps) / since;
      const double eta = elapsed * (tEnd - sim.time()) / std::max(sim.time(), 1e-300);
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
        notes +=
            fmt::format("  (penetration in {} steps, nearest {:.2f} dp at t = {:.4f} s)",
                        dg.penetrations, dg.closest_gap / params.numerics.spacing, dg.closest_time);
      fmt::print("t = {:.4f}/{:g} s  dt = {:.3e} s  step {}  {:.0f} steps/s  ETA {}{}\n",
                 sim.time(), tEnd, sim.nextDt(), sim.steps(), rate, duration(eta), notes);
      std::fflush(stdout);
      lastReport = now;
      lastSteps = sim.steps();
    }
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  writeFrame();
  if (sim.time() > lastSample) sample();  // the end state, unless just written
  const auto dg = sim.diagnostics();
  fmt::print(
      "done      t = {:.6g} s in {} steps, wall {:.2f} s, {:.3g} particle-steps/s "
      "({:.3g} us per particle-step)\n",
      sim.time(), sim.steps(), wall,
      static_cast<double>(n) * static_cast<double>(sim.steps()) / wall,
      1e6 * wall / (static_cast<double>(n) * static_cast<double>(sim.steps())));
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
  fmt::print("output    {} ({} frames){}\n", frames.collectionPath().string(), frames.frames(),
             probes ? ", probes.csv" : "");
}

template <int D>
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Times `steps` calls of step() `repeat` times after a warm-up; returns
/// the wall seconds of each repetition and, through `coupling`, the
/// coupling seconds within each.
template <class Step, class CouplingClock>
std::vector<double> timeSteps(const BenchOptions& opt, Step step, CouplingClock couplingSeconds,
                              std::vector<double>& coupling) {
  for (int k = 0; k < 2; ++k) step();  // warm-up: buffers sized, pages touched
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
      const std::vector<double> wall = timeSteps(
          opt, [&] { bodies ? coupler->step() : alone->step(); },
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
}

}  // namespace

void runCase(const Case& c, const RunOptions& opt) {
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  if (c.fluid.dimension == 2)
    runD<2>(c, opt);
  else
    runD<3>(c, opt);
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
