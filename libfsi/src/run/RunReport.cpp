/// \file RunReport.cpp
/// What a run says: its set-up, its progress and its summary, line by line
/// to the RunObserver.
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <fsi/BodyParticles.hpp>
#include <limits>

#include "DriverImpl.hpp"

namespace fsi::run {

std::string duration(double s) {
  if (!std::isfinite(s)) return "?";
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, (t / 60) % 60);
  if (t >= 60) return fmt::format("{}m{:02d}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

namespace {

const char* kernelName(sph::KernelType k) {
  return k == sph::KernelType::CubicSpline ? "cubic B-spline" : "Wendland C2";
}

const char* materialName(MaterialParams::Model m) {
  switch (m) {
    case MaterialParams::Model::NeoHookean:
      return "neo-Hookean";
    case MaterialParams::Model::StVenantKirchhoff:
      return "St Venant-Kirchhoff";
    default:
      return "linear elastic";
  }
}

const char* couplingName(Coupling c) {
  switch (c) {
    case Coupling::Aitken:
      return "implicit, Aitken relaxation";
    case Coupling::IqnIls:
      return "implicit, IQN-ILS";
    default:
      return "explicit staggered";
  }
}

/// The fluid's set-up: particles, kernel, EOS, viscosity, boundary, the
/// first dt, the domain.
template <int D>
void reportFluid(const sph::Simulation<D>& sim, RunObserver& out) {
  const auto& p = sim.params();
  const auto& P = sim.particles();
  const auto dg = sim.diagnostics();
  const auto& dom = sim.domain();
  out.line(fmt::format("case      {} ({}D)", p.name, D));
  out.line(fmt::format("particles {} fluid, {} boundary ({} total)", dg.fluid_particles,
                       P.size() - dg.fluid_particles, P.size()));
  out.line(fmt::format("kernel    {}, dp = {:g} m, h = {:g} m ({:g} dp), support 2h",
                       kernelName(p.numerics.kernel), p.numerics.spacing, sim.h(),
                       p.numerics.h_factor));
  out.line(
      fmt::format("EOS       Murnaghan: rho0 = {:g} kg/m^3, gamma = {:g}, k0 = {:.6g} Pa, c0 = "
                  "{:.6g} m/s",
                  sim.eos().rho0, sim.eos().gamma, sim.eos().k0, sim.eos().c0()));
  out.line(fmt::format(
      "viscosity artificial Q1 = {:g} (quadratic), Q2 = {:g} (linear){}; dynamic {:g} Pa s",
      p.fluid.q1, p.fluid.q2,
      p.fluid.boundary_viscosity == 1.0
          ? std::string()
          : fmt::format(", x {:g} between fluid and boundary", p.fluid.boundary_viscosity),
      p.fluid.viscosity));
  if (p.numerics.boundary == sph::BoundaryType::Modified)
    out.line("boundary  modified dynamic (mDBC: density from each ghost node)");
  else if (p.numerics.boundary == sph::BoundaryType::Generalized)
    out.line(
        "boundary  generalized wall (Adami et al. 2012: pressure from the fluid, with rho (g - a) "
        ". r)");
  else
    out.line("boundary  dynamic (density from continuity)");
  if (p.numerics.density_diffusion > 0.0)
    out.line(fmt::format(
        "diffusion density diffusion delta = {:g} (Molteni-Colagrossi, hydrostatic part removed)",
        p.numerics.density_diffusion));
  out.line(fmt::format("Shepard   {}", p.numerics.shepard_every > 0
                                           ? fmt::format("every {} steps", p.numerics.shepard_every)
                                           : std::string("off")));
  const auto& L = sim.dtLimits();
  out.line(fmt::format(
      "dt        {:.4g} s at start, limited by {} (sound {:.3g}, force {:.3g}, viscous {:.3g}); "
      "CFL {:g}",
      L.dt(), L.limiting(), L.sound, L.force, L.viscous, p.numerics.cfl));
  std::string lo, hi;
  for (int d = 0; d < D; ++d) {
    lo += fmt::format("{}{:g}", d ? ", " : "", dom.min[d]);
    hi += fmt::format("{}{:g}", d ? ", " : "", dom.max[d]);
  }
  std::string open;
  for (const sph::DomainFace& f : p.outflow) open += (open.empty() ? "" : ", ") + sph::faceName(f);
  out.line(fmt::format(
      "domain    [{}] .. [{}] m; particles leaving it are removed{}", lo, hi,
      open.empty() ? std::string() : "; fluid may leave through " + open + " (outflow)"));
  out.line(fmt::format("threads   {}", omp_get_max_threads()));
}

}  // namespace

template <int D>
void DriverD<D>::reportSetup() const {
  const sph::Simulation<D>& s = sim();
  const sph::CaseParams& params = case_.fluid;
  reportFluid(s, observer_);
  for (std::size_t k = 0; k < coupler_.bodyCount(); ++k) {
    const auto& b = coupler_.body(k).params();
    say(fmt::format(
        "body      '{}': {} particles, mass {:.6g} kg{}, centre of mass ({:g}, {:g}, {:g}) m",
        b.name, coupler_.structureParticles(k), b.mass, D == 2 ? "/m" : "", b.position[0],
        b.position[1], b.position[2]));
  }
  for (std::size_t k = 0; k < coupler_.solidCount(); ++k) {
    const ElasticStructure& so = coupler_.solid(k);
    const SolidParams& p = so.solid().params();
    say(fmt::format(
        "solid     '{}': {} {} elements, {} nodes, {} DOFs; {} E = {:g} Pa, nu = {:g}, rho = {:g} "
        "kg/m^3; {} interface particles; {} coupling; PETSc prefix {}",
        so.name(), p.mesh.elementCount(), elementName(p.mesh.type), p.mesh.nodes.size(),
        so.solid().dofs(), materialName(p.material.model), p.material.youngs_modulus,
        p.material.poisson_ratio, p.material.density,
        coupler_.structureParticles(coupler_.bodyCount() + k), couplingName(so.spec().coupling),
        so.solid().params().options_prefix));
  }
  for (std::size_t k = coupler_.bodyCount() + coupler_.solidCount(); k < coupler_.structureCount();
       ++k)
    say(fmt::format("interface '{}': {} particles (an external code's structure)",
                    coupler_.structure(k).name(), coupler_.structureParticles(k)));
  {
    // The fluid not created where a structure is: never silent.
    std::vector<const Structure*> all;
    for (std::size_t k = 0; k < coupler_.structureCount(); ++k)
      all.push_back(&coupler_.structure(k));
    const std::vector<std::size_t> displaced = displacedFluid<D>(params, case_.bodies, all);
    const double dp = params.numerics.spacing, cell = D == 2 ? dp * dp : dp * dp * dp;
    double total = static_cast<double>(s.diagnostics().fluid_particles);
    for (std::size_t n : displaced) total += static_cast<double>(n);
    for (std::size_t k = 0; k < displaced.size(); ++k) {
      if (displaced[k] == 0) continue;
      const std::size_t nb = coupler_.bodyCount(), ns = coupler_.solidCount();
      const std::string who =
          k < nb        ? fmt::format("body[{}] '{}'", k, case_.bodies[k].name)
          : k < nb + ns ? fmt::format("solid[{}] '{}'", k - nb, coupler_.structure(k).name())
                        : fmt::format("interface '{}'", coupler_.structure(k).name());
      say(fmt::format(
          "fluid     {} takes the place of {} fluid particles of the fluid blocks ({:.4g} m{} of "
          "water, {:.3g} % of it): not created there",
          who, displaced[k], static_cast<double>(displaced[k]) * cell,
          D == 2 ? "^2 per metre" : "^3", 100.0 * static_cast<double>(displaced[k]) / total));
    }
  }
  for (const std::string& w : case_.warnings)
    say(w.find("warning") == std::string::npos ? "warning   " + w : w);
  for (std::size_t k = 0; k < case_.load_meshes.size(); ++k) {
    const LoadMeshSpec& m = case_.load_meshes[k];
    say(fmt::format("loads     '{}': body '{}''s loads on {} nodes of {} ({} {} elements)", m.name,
                    case_.bodies[m.body].name, nodal_.loads()[k].nodes().size(), m.mesh.path,
                    m.mesh.elementCount(), elementName(m.mesh.type)));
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
    // Where the case states its expected v_max (max_velocity: c0 = 10
    // v_max), it is taken at its word (a settling column falls nowhere);
    // the run's own check warns if the flow outruns it.
    const double vfall = hi > lo ? std::sqrt(2.0 * gn * (hi - lo)) : 0.0;
    if (!params.fluid.sound.max_velocity && vfall > 0.1 * s.eos().c0())
      say(fmt::format(
          "warning   c0 = {:.4g} m/s is below 10 x sqrt(2 g H) = {:.4g} m/s, the speed of a fall "
          "over the fluid's height H = {:.4g} m: the weakly compressible assumption needs c0 >= "
          "10 v_max (raise fluid.sound_speed, or give the expected max_velocity)",
          s.eos().c0(), 10.0 * vfall, hi - lo));
  }
  if (opt_.output.empty()) return;
  std::string every;
  if (ckSteps_ > 0) every += fmt::format("every {} steps", ckSteps_);
  if (ckSeconds_ > 0.0)
    every +=
        fmt::format("{}every {} of wall time", every.empty() ? "" : ", ", duration(ckSeconds_));
  say(fmt::format("checkpoint {} into {}; SIGINT/SIGTERM write one and stop",
                  every.empty() ? std::string("only on a stop") : every,
                  (opt_.output / "checkpoints").string()));
}

template <int D>
void DriverD<D>::reportProgress(Clock::time_point now) {
  const sph::Simulation<D>& s = sim();
  const double tEnd = endTime();
  const double since = std::chrono::duration<double>(now - lastReport_).count();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = static_cast<double>(s.steps() - lastSteps_) / since;
  const double eta = elapsed * (tEnd - s.time()) / std::max(s.time() - time0_, 1e-300);
  const auto dg = s.diagnostics();
  std::string notes;
  if (coupler_.scheme() != Coupling::Explicit)
    notes += fmt::format("  {:.1f} coupling iterations/step",
                         static_cast<double>(intervalIterations_) /
                             static_cast<double>(std::max<std::int64_t>(intervalSteps_, 1)));
  intervalIterations_ = intervalSteps_ = 0;
  if (dg.lost_fluid)
    notes += fmt::format("  ({} fluid particles lost through the domain)", dg.lost_fluid);
  if (dg.outflow_fluid) notes += fmt::format("  ({} out through the outflow)", dg.outflow_fluid);
  if (dg.penetrations)
    notes += fmt::format("  (penetration in {} steps, nearest {:.2f} dp at t = {:.4f} s)",
                         dg.penetrations, dg.closest_gap / case_.fluid.numerics.spacing,
                         dg.closest_time);
  say(fmt::format("t = {:.4f}/{:g} s  dt = {:.3e} s  step {}  {:.0f} steps/s  ETA {}{}", s.time(),
                  tEnd, s.nextDt(), s.steps(), rate, duration(eta), notes));
  lastReport_ = now;
  lastSteps_ = s.steps();
}

template <int D>
void DriverD<D>::reportSummary(double wall) const {
  const sph::Simulation<D>& s = sim();
  const auto dg = s.diagnostics();
  const std::size_t n = s.particles().size();
  const double stepsRun = static_cast<double>(std::max<std::int64_t>(s.steps() - steps0_, 1));
  say(fmt::format(
      "done      t = {:.6g} s in {} steps{}, wall {:.2f} s, {:.3g} particle-steps/s ({:.3g} us "
      "per particle-step)",
      s.time(), s.steps(),
      steps0_ > 0 ? fmt::format(" ({} since the restart)", s.steps() - steps0_) : std::string(),
      wall, static_cast<double>(n) * stepsRun / wall,
      1e6 * wall / (static_cast<double>(n) * stepsRun)));
  if (coupler_.structureCount() > 0)
    say(fmt::format(
        "coupling  {:.2f} s of the run's {:.2f} s ({:.2f} %): load sums, structure advance, "
        "structure particle motion",
        coupler_.couplingSeconds(), wall, 100.0 * coupler_.couplingSeconds() / wall));
  if (coupler_.scheme() != Coupling::Explicit)
    say(fmt::format(
        "coupling  implicit: {:.2f} sub-iterations per step on average, at most {}; {} steps of {} "
        "stopped at the cap before the tolerance",
        static_cast<double>(iterationSum_) /
            static_cast<double>(std::max<std::int64_t>(s.steps(), 1)),
        iterationMax_, unconverged_, s.steps()));
  say(fmt::format(
      "fluid     mass {:.9g} kg (change {:.3g}), {} particles lost through the domain{}",
      dg.fluid_mass, dg.fluid_mass - mass0_, dg.lost_fluid, lostFaces()));
  if (!case_.fluid.outflow.empty()) {
    const sph::Departures& dep = s.departures();
    std::string faces;
    for (const sph::DomainFace& f : case_.fluid.outflow)
      faces += fmt::format("{}{} {}", faces.empty() ? "" : ", ", sph::faceName(f),
                           dep.outflow_by_face[static_cast<std::size_t>(2 * f.axis + f.upper)]);
    say(
        fmt::format("outflow   {} fluid particles ({:.6g} kg{}, {:.3g} % of the fluid) left "
                    "through the outflow faces ({})",
                    dep.outflow_fluid, dep.outflow_mass, D == 2 ? "/m" : "",
                    100.0 * static_cast<double>(dep.outflow_fluid) /
                        static_cast<double>(std::max<std::int64_t>(fluid0_, 1)),
                    faces));
  }
  if (dg.lost_boundary)
    say(fmt::format(
        "boundary  {} wall, gate or structure particles left the domain and were removed",
        dg.lost_boundary));
  if (dg.penetrations)
    say(fmt::format(
        "warning   penetration: in {} steps a fluid particle came within {:g} dp of a boundary "
        "particle (reached the boundary's surface); nearest {:.3f} dp at t = {:.6g} s. Loads "
        "near then are not to be trusted: refine dp, or raise c0",
        dg.penetrations, sph::kPenetrationGap, dg.closest_gap / case_.fluid.numerics.spacing,
        dg.closest_time));
  else
    say(fmt::format("boundary  no penetration (nearest fluid-boundary pair never below {:g} dp)",
                    sph::kPenetrationGap));
  if (out_)
    say(fmt::format("output    {} ({} frames){}", out_->collectionPath().string(), out_->frames(),
                    std::string(out_->hasProbes() ? ", probes.csv" : "") +
                        (out_->hasSensors() ? ", sensors.csv" : "")));
}

template <int D>
std::string DriverD<D>::lostFaces() const {
  const sph::Departures& dep = sim().departures();
  std::string by;
  for (int f = 0; f < 7; ++f)
    if (dep.lost_by_face[static_cast<std::size_t>(f)] > 0)
      by += fmt::format("{}{} {}", by.empty() ? "" : ", ", sph::departureFaceName(f),
                        dep.lost_by_face[static_cast<std::size_t>(f)]);
  return by.empty() ? std::string() : " (" + by + ")";
}

template std::string DriverD<2>::lostFaces() const;
template std::string DriverD<3>::lostFaces() const;
template void DriverD<2>::reportSetup() const;
template void DriverD<3>::reportSetup() const;
template void DriverD<2>::reportProgress(Clock::time_point);
template void DriverD<3>::reportProgress(Clock::time_point);
template void DriverD<2>::reportSummary(double) const;
template void DriverD<3>::reportSummary(double) const;

}  // namespace fsi::run
