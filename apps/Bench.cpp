/// \file Bench.cpp
/// The `bench` command: times the solver's step on a case.
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <fsi/Coupler.hpp>
#include <fsi/Error.hpp>
#include <memory>
#include <sph/Error.hpp>
#include <sph/Simulation.hpp>
#include <string>
#include <vector>

#include "Run.hpp"

namespace sphfsi::app {
namespace {

using Clock = std::chrono::steady_clock;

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

void benchCase(const Case& c, const BenchOptions& opt) {
  if (opt.threads.empty() || opt.steps < 1 || opt.repeat < 1)
    throw sph::Error("bench: need at least one thread count, step and repetition");
  if (c.fluid.dimension == 2)
    benchD<2>(c, opt);
  else
    benchD<3>(c, opt);
}

}  // namespace sphfsi::app
