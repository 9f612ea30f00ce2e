#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sph/Error.hpp>
#include <sph/Geometry.hpp>
#include <sph/Kernel.hpp>
#include <sph/Simulation.hpp>
#include <sph/Viscosity.hpp>
#include <sph/io/WriteGuard.hpp>
#include <sph/io/detail/FaultHooks.hpp>
#include <string>
#include <type_traits>

#include "BoundaryModel.hpp"
#include "Ordering.hpp"
#include "PairPasses.hpp"
#include "TimeStep.hpp"

namespace sph {

using namespace detail;  // the pair passes, the ordering, the boundary model

namespace {
/// Adds the wall time from its construction to its destruction to `sum`.
class Lap {
 public:
  explicit Lap(double& sum) : sum_(sum), t0_(omp_get_wtime()) {}
  ~Lap() { sum_ += omp_get_wtime() - t0_; }
  Lap(const Lap&) = delete;
  Lap& operator=(const Lap&) = delete;

 private:
  double& sum_;
  double t0_;
};
}  // namespace

template <int D>
struct Simulation<D>::Impl {
  std::unique_ptr<PairPasses<D>> passes;  // the pair loops, for this CPU
  PassParams pass;                        // their constants
  // Its f64 holds, from the sort to the density correction, the continuity
  // rate at the start of the step, then the Shepard filter's output.
  OrderingScratch ordering;
  std::unique_ptr<BoundaryModel<D>> boundary;
  std::uint64_t layout = 0;  // numbers the particles' order (PairPasses::pack)
  bool structures = false;   // any loaded particle, Particles::isLoaded (init, restoreState)
  // The structure particles' velocities before placeStructure() (v^n),
  // in particle order.
  std::array<std::vector<double>, D> placedFrom;
};

namespace {
constexpr std::int32_t kFluidKind = static_cast<std::int32_t>(Kind::Fluid);
constexpr std::int32_t kStructureKind = static_cast<std::int32_t>(Kind::Structure);

/// The integrated density of particle i, from r (its density advanced by
/// its rate): the fluid's r; a boundary particle's max(rho0, r) where the
/// integrator advances its density, else its density unchanged (where the
/// boundary model sets it: BoundaryModel::sets(), every boundary particle
/// or those with a ghost node, Particles::hasGhost()). Over raw arrays and
/// branch-free, so that the drift's and the correction's loops vectorise.
template <int D>
struct DensityRule {
  const std::int32_t* kind;
  const double *g0, *g1, *g2;
  bool ghostsSet, allSet;
  double rho0;
  DensityRule(const Particles<D>& P, const BoundaryModel<D>& bm, double rho0_)
      : kind(P.kind.data()),
        g0(P.ghost[0].data()),
        g1(P.ghost[1].data()),
        g2(P.ghost[D - 1].data()),
        ghostsSet(bm.sets() == BoundaryModel<D>::Sets::Ghosts),
        allSet(bm.sets() == BoundaryModel<D>::Sets::All),
        rho0(rho0_) {}
  double operator()(std::size_t i, double rho, double r) const {
    double g = 0.0;  // as Particles::hasGhost()
    g += g0[i] * g0[i];
    g += g1[i] * g1[i];
    if constexpr (D == 3) g += g2[i] * g2[i];
    const bool integrates = !(allSet | (ghostsSet & (g > 0.0)));
    const double clamped = rho0 < r ? r : rho0;  // std::max(rho0, r)
    const double boundary = integrates ? clamped : rho;
    return kind[i] == kFluidKind ? r : boundary;
  }
};

/// Inside a parallel region: v += h a for the fluid particles (a kick),
/// each field over raw arrays so that it vectorises; no barrier at the end.
template <int D>
void kickFluid(Particles<D>& P, double h) {
  const std::size_t n = P.size();
  const std::int32_t* __restrict kind = P.kind.data();
  for (int d = 0; d < D; ++d) {
    double* __restrict v = P.v[d].data();
    const double* __restrict a = P.a[d].data();
#pragma omp for simd schedule(static) nowait
    for (std::size_t i = 0; i < n; ++i) v[i] = kind[i] == kFluidKind ? v[i] + h * a[i] : v[i];
  }
}

template <int D>
bool anyStructure(const Particles<D>& P) {
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.isLoaded(i)) return true;
  return false;
}
}  // namespace

template <int D>
Simulation<D>::Simulation(const CaseParams& params) : params_(params), eos_(makeEos(params.fluid)) {
  validate(params_);
  pts_ = buildParticles<D>(params_, eos_);
  init();
}

template <int D>
Simulation<D>::Simulation(const CaseParams& params, Particles<D> particles)
    : params_(params), eos_(makeEos(params.fluid)), pts_(std::move(particles)) {
  validate(params_);
  init();
}

template <int D>
Simulation<D>::~Simulation() = default;

template <int D>
void Simulation<D>::init() {
  if (params_.dimension != D) throw Error("simulation: case dimension does not match the solver");
  impl_ = std::make_unique<Impl>();
  h_ = params_.numerics.h_factor * params_.numerics.spacing;
  impl_->boundary = BoundaryModel<D>::make(params_, h_, eos_);
  impl_->passes = makePairPasses<D>();
  impl_->pass = passParams(params_, eos_, h_);
  if (pts_.size() == 0) throw Error("simulation: the case creates no particles");
  // The particles were built by appending: give back the growth reserve.
  pts_.forEachField([](auto& f) { f.shrink_to_fit(); });
  domain_ = params_.domain ? *params_.domain : defaultDomain<D>(pts_, h_);
  grid_ = CellGrid<D>(domain_, 2.0 * h_ / kReach<D>);
  for (std::size_t i = 0; i < pts_.size(); ++i) {
    std::array<double, D> pos;
    for (int d = 0; d < D; ++d) pos[d] = pts_.x[d][i];
    if (grid_.cellOf(pos) < 0) {
      std::string at;
      for (int d = 0; d < D; ++d) at += (d ? ", " : "") + std::to_string(pos[d]);
      throw Error("domain: a particle starts outside [domain], at (" + at +
                  "); enlarge it to hold every block, wall and gate");
    }
  }
  updateGates();
  if (!sortByCell(pts_, grid_, impl_->ordering))  // checked above
    throw Error("domain: a particle starts outside [domain]");
  impl_->structures = anyStructure(pts_);
  computeRates();
}

template <int D>
void Simulation<D>::updateGates() {
  if (params_.gates.empty()) return;
  for (std::size_t i = 0; i < pts_.size(); ++i) {
    const std::int32_t g = pts_.group[i];
    if (g < 0 || pts_.kind[i] != static_cast<std::int32_t>(Kind::Wall)) continue;
    const GateSpec& gate = params_.gates[static_cast<std::size_t>(g)];
    const bool moving = gate.motion == GateSpec::Motion::Lift && t_ >= gate.start_time;
    pts_.v[D - 1][i] = moving ? gate.speed : 0.0;
  }
}

template <int D>
void Simulation<D>::applyBoundaryModel() {
  const Lap lap(times_.boundary);
  impl_->boundary->beforeEvaluation(pts_, grid_);
}

template <int D>
void Simulation<D>::beforePlacement() {
  Impl& I = *impl_;
  for (int d = 0; d < D; ++d) I.placedFrom[d].clear();
  for (std::size_t i = 0; i < pts_.size(); ++i)
    if (pts_.isStructure(i))
      for (int d = 0; d < D; ++d) I.placedFrom[d].push_back(pts_.v[d][i]);
}

// The structure particles' acceleration over the step, (v^{n+1} - v^n) /
// dt, for the generalized wall's a_w (BoundaryModel.hpp): exact for a
// constant acceleration; from the saved particles alone, so a restored
// state or an implicit coupler's repeated step gives the same.
template <int D>
void Simulation<D>::afterPlacement() {
  Impl& I = *impl_;
  const double inv = dt_ > 0.0 ? 1.0 / dt_ : 0.0;
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts_.size(); ++i)
    if (pts_.isStructure(i)) {
      for (int d = 0; d < D; ++d) pts_.a[d][i] = (pts_.v[d][i] - I.placedFrom[d][k]) * inv;
      ++k;
    }
}

template <int D>
const char* Simulation<D>::instructionSet() {
  return pairPassesIsa();
}

template <int D>
void Simulation<D>::computeRates() {
  applyBoundaryModel();
  Impl& I = *impl_;
  const std::size_t n = pts_.size();
  std::optional<Lap> lap(std::in_place, times_.pack);
  I.passes->pack(pts_, &eos_, I.layout);
  lap.emplace(times_.rates);
  // Zero except where a loaded particle (a structure's, a named wall's)
  // sees fluid; none without one.
  const bool structures = I.structures;
  for (int d = 0; d < D; ++d) {
    fpress_[d].assign(structures ? n : 0, 0.0);
    fvisc_[d].assign(structures ? n : 0, 0.0);
  }
  const RateMaxima r = I.passes->rates(pts_, grid_, I.pass, fpress_, fvisc_);
  lap.reset();
  limits_ = timeStepLimits(params_, h_, r.cmax, r.mumax, r.amax2);
  const double dp = params_.numerics.spacing;
  gap_ = r.gap;
  if (gap_ < kPenetrationGap * dp) {
    ++penetrations_;
    if (gap_ < closest_) closest_ = gap_, closestTime_ = t_;
  }
}

template <int D>
void Simulation<D>::computeDensityRates() {
  Impl& I = *impl_;
  {
    const Lap lap(times_.pack);
    I.passes->pack(pts_, nullptr, I.layout);
  }
  const Lap lap(times_.density);
  I.passes->density(pts_, grid_, I.pass);
}

template <int D>
void Simulation<D>::applyShepardFilter() {
  Impl& I = *impl_;
  {
    const Lap lap(times_.pack);
    I.passes->pack(pts_, nullptr, I.layout);
  }
  const Lap lap(times_.shepard);
  std::vector<double>& out = I.ordering.f64;
  out.assign(pts_.rho.begin(), pts_.rho.end());
  I.passes->shepard(pts_, grid_, I.pass, out);
  pts_.rho.swap(out);
}

template <int D>
void Simulation<D>::requirePhase(Phase want, const char* call) const {
  if (phase_ == want) return;
  static const char* const names[] = {"before beginStep()", "after beginStep()", "after drift()"};
  throw Error(std::string("simulation: ") + call + "() called " + names[static_cast<int>(phase_)] +
              "; the step's order is beginStep(), drift(), " + "placeStructure(), endStep()");
}

// The step, kick-drift-kick with the density as a configuration variable
// (see Simulation.hpp): beginStep() is the first kick and the continuity
// rate at x^n, drift() the drift, endStep() the evaluation at x^{n+1}, the
// density's correction and the second kick.
template <int D>
void Simulation<D>::step() {
  beginStep();
  drift(StructureDrift::WithVelocity);
  endStep();
}

template <int D>
double Simulation<D>::beginStep() {
  requirePhase(Phase::Ready, "beginStep");
  dt_ = nextDt();
  const double half = 0.5 * dt_;
  {
    const Lap lap(times_.integrate);
    updateGates();
    // 1. Kick: v^{n+1/2} = v^n + dt/2 a^n.
#pragma omp parallel
    kickFluid(pts_, half);
  }
  // 2. Continuity at x^n with v^{n+1/2} (the density must be advanced with
  //    the half-step velocity: rates taken from one simultaneous evaluation
  //    make the acoustic modes grow like forward Euler).
  computeDensityRates();
  phase_ = Phase::Kicked;
  return dt_;
}

template <int D>
void Simulation<D>::drift(StructureDrift structure) {
  requirePhase(Phase::Kicked, "drift");
  const Lap lap(times_.integrate);
  const double dt = dt_;
  const double stop = nextStop();
  const bool lands = dt == stop - t_;  // lands on the stop (or end_time) exactly
  const double rho0 = eos_.rho0;
  const BoundaryModel<D>& bm = *impl_->boundary;
  // 3. Drift: x^{n+1} = x^n + dt v^{n+1/2}, rho* = rho^n + dt drho(x^n).
  //    Loops over raw arrays, one field at a time, so that they vectorise.
  const bool placed = structure == StructureDrift::Placed;
  const std::size_t n = pts_.size();
  const std::int32_t* __restrict kind = pts_.kind.data();
#pragma omp parallel
  {
    for (int d = 0; d < D; ++d) {
      double* __restrict x = pts_.x[d].data();
      const double* __restrict v = pts_.v[d].data();
#pragma omp for simd schedule(static) nowait
      for (std::size_t i = 0; i < n; ++i)
        x[i] = placed && kind[i] == kStructureKind ? x[i] : x[i] + dt * v[i];
    }
    double* __restrict rho = pts_.rho.data();
    const double* __restrict drho = pts_.drho.data();
    const DensityRule<D> integrated(pts_, bm, rho0);
#pragma omp for simd schedule(static) nowait
    for (std::size_t i = 0; i < n; ++i) rho[i] = integrated(i, rho[i], rho[i] + dt * drho[i]);
  }
  t_ = lands ? stop : t_ + dt;
  ++nsteps_;
  phase_ = Phase::Drifted;
}

template <int D>
void Simulation<D>::endStep() {
  requirePhase(Phase::Drifted, "endStep");
  Impl& I = *impl_;
  const double half = 0.5 * dt_;
  const double rho0 = eos_.rho0;
  const BoundaryModel<D>& bm = *I.boundary;
  {
    const Lap lap(times_.order);
    // The sort finds particles that left the domain (rarely any): they are
    // removed, and the rest sorted.
    if (!sortByCell(pts_, grid_, I.ordering)) {
      removeOutside(pts_, grid_, I.ordering, domain_, params_.outflow, dep_, t_);
      if (!sortByCell(pts_, grid_, I.ordering))
        throw Error("simulation: a particle outside the domain after removing those outside");
    }
    ++I.layout;
  }
  // 4. Forces at x^{n+1} with rho*, and the continuity rate at x^{n+1};
  //    the density is then corrected to the trapezoidal rule (second order).
  //    The rate at the start of the step moves to the scratch (the
  //    evaluation sets every particle's drho).
  std::vector<double>& drhoLeft = I.ordering.f64;
  pts_.drho.swap(drhoLeft);
  computeRates();
  const std::size_t m = pts_.size();
  std::optional<Lap> lap(std::in_place, times_.integrate);
#pragma omp parallel
  {
    double* __restrict rho = pts_.rho.data();
    const double* __restrict drho = pts_.drho.data();
    const double* __restrict left = drhoLeft.data();
    const DensityRule<D> integrated(pts_, bm, rho0);
#pragma omp for simd schedule(static) nowait
    for (std::size_t i = 0; i < m; ++i)
      rho[i] = integrated(i, rho[i], rho[i] + half * (drho[i] - left[i]));
    // 5. Kick: v^{n+1} = v^{n+1/2} + dt/2 a^{n+1}.
    kickFluid(pts_, half);
  }
  lap.reset();
  // 6. The Shepard filter every N steps.
  const int every = params_.numerics.shepard_every;
  if (every > 0 && nsteps_ % every == 0) applyShepardFilter();
  if (nsteps_ == io::faultNanStep())  // a test hook (sph/io/detail/FaultHooks.hpp)
    for (std::size_t i = 0; i < m; ++i)
      if (pts_.isFluid(i)) {
        pts_.v[0][i] = std::numeric_limits<double>::quiet_NaN();
        break;
      }
  phase_ = Phase::Ready;
}

template <int D>
Diagnostics Simulation<D>::diagnostics() const {
  Diagnostics dg;
  for (std::size_t i = 0; i < pts_.size(); ++i) {
    if (!pts_.isFluid(i)) continue;
    ++dg.fluid_particles;
    dg.fluid_mass += pts_.mass[i];
    double v2 = 0.0;
    for (int d = 0; d < D; ++d) v2 += pts_.v[d][i] * pts_.v[d][i];
    dg.kinetic_energy += 0.5 * pts_.mass[i] * v2;
    dg.max_speed = std::max(dg.max_speed, std::sqrt(v2));
  }
  dg.lost_fluid = dep_.lost_fluid;
  dg.outflow_fluid = dep_.outflow_fluid;
  dg.outflow_mass = dep_.outflow_mass;
  dg.lost_boundary = dep_.lost_boundary;
  dg.boundary_gap = gap_;
  dg.penetrations = penetrations_;
  dg.closest_gap = closest_;
  dg.closest_time = closestTime_;
  dg.last_lost = dep_.last_lost;
  return dg;
}

template <int D>
void Simulation<D>::saveState(State& s) const {
  requirePhase(Phase::Ready, "saveState");
  s.particles = pts_;
  s.grid = grid_;
  s.t = t_;
  s.steps = nsteps_;
  s.limits = limits_;
  s.departures = dep_;
  s.penetrations = penetrations_;
  s.gap = gap_;
  s.closest = closest_;
  s.closest_time = closestTime_;
  s.fpress = fpress_;
  s.fvisc = fvisc_;
}

template <int D>
void Simulation<D>::restoreState(const State& s) {
  requirePhase(Phase::Ready, "restoreState");
  pts_ = s.particles;
  grid_ = s.grid;
  ++impl_->layout;
  impl_->structures = anyStructure(pts_);
  t_ = s.t;
  nsteps_ = s.steps;
  limits_ = s.limits;
  dep_ = s.departures;
  penetrations_ = s.penetrations;
  gap_ = s.gap;
  closest_ = s.closest;
  closestTime_ = s.closest_time;
  fpress_ = s.fpress;
  fvisc_ = s.fvisc;
}

template <int D>
std::size_t Simulation<D>::bytes() const {
  std::size_t b = pts_.bytes() + grid_.bytes();
  const Impl& I = *impl_;
  b += I.passes->bytes();
  for (int d = 0; d < D; ++d) b += (fpress_[d].capacity() + fvisc_[d].capacity()) * sizeof(double);
  b += I.ordering.bytes() + I.boundary->bytes();
  for (int d = 0; d < D; ++d) b += I.placedFrom[d].capacity() * sizeof(double);
  return b;
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace sph
