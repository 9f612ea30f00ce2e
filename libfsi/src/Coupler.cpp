#include <chrono>
#include <cmath>
#include <deque>
#include <fsi/Coupler.hpp>
#include <fsi/Error.hpp>
#include <fsi/StateBag.hpp>
#include <string>

#include "Relaxation.hpp"

namespace fsi {

namespace {
/// Adds the wall time of its scope to a counter.
struct ScopeTimer {
  double& total;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  ~ScopeTimer() {
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
};
}  // namespace

template <int D>
Coupler<D>::Coupler(const sph::CaseParams& fluid, std::vector<BodySpec> bodies,
                    std::vector<SolidSpec> solids, std::vector<std::unique_ptr<Structure>> others)
    : specs_(std::move(bodies)), solidCount_(solids.size()) {
  for (const BodySpec& b : specs_) structures_.push_back(makeRigidStructure<D>(b, fluid));
  for (const SolidSpec& s : solids) {
    if (s.solid.mesh.dim != D)
      throw Error("solid '" + s.solid.name + "': its mesh is " + std::to_string(s.solid.mesh.dim) +
                  "D in a " + std::to_string(D) + "D case");
    structures_.push_back(std::make_unique<ElasticStructure>(s, fluid.numerics.spacing));
  }
  for (auto& s : others) structures_.push_back(std::move(s));
  sph::Particles<D> P = particlesWithBodies<D>(fluid, specs_, structures_);
  // Ids are 0..N-1 in push order: the structure particles come last, each
  // structure's in its point order.
  pointById_.assign(P.size(), 0);
  std::size_t first = P.size();
  for (const auto& s : structures_) first -= s->referencePoints().size();
  for (const auto& s : structures_) {
    firstId_.push_back(first);
    for (std::size_t j = 0; j < s->referencePoints().size(); ++j) pointById_[first++] = j;
  }
  sim_ = std::make_unique<sph::Simulation<D>>(fluid, std::move(P));
  loads_.assign(structures_.size(), BodyLoads{});
  exchange_.resize(structures_.size());
  state_.resize(structures_.size());
  subcycles_.assign(structures_.size(), 1);
  fixedPoint_ = std::make_unique<detail::FixedPoint>();
  if (!solids.empty()) {
    scheme_ = solids.front().coupling;
    fixedPoint_->scheme = scheme_;
    fixedPoint_->tolerance = solids.front().coupling_tolerance;
    fixedPoint_->max_iterations = solids.front().coupling_iterations;
  }
  windows_.resize(structures_.size());
  for (std::size_t k = 0; k < solids.size(); ++k) {
    Window& w = windows_[specs_.size() + k];
    w.every = solids[k].advance_every;
    if (w.every < 1)
      throw Error("solid '" + solids[k].solid.name + "': advance_every must be >= 1");
    if (w.every > 1 && scheme_ != Coupling::Explicit)
      throw Error("solid '" + solids[k].solid.name +
                  "': advance_every > 1 needs explicit coupling (implicit sub-iterations repeat "
                  "every fluid step)");
    const std::size_t n = structures_[specs_.size() + k]->referencePoints().size();
    w.impulseP.assign(n, Vec3{});
    w.impulseV.assign(n, Vec3{});
    w.position.assign(n, Vec3{});
  }
  gatherLoads();
}

template <int D>
Coupler<D>::~Coupler() = default;

template <int D>
double Coupler<D>::residual() const {
  return fixedPoint_->residual;
}

template <int D>
const RigidBody& Coupler<D>::body(std::size_t k) const {
  return dynamic_cast<const RigidStructure&>(*structures_.at(k)).body();
}

template <int D>
const ElasticStructure& Coupler<D>::solid(std::size_t k) const {
  return dynamic_cast<const ElasticStructure&>(*structures_.at(specs_.size() + k));
}

// The coupled algorithm: explicit, staggered, the structure advancing with
// the fluid loads of the step's start. Every structure particle's state at
// t^{n+1} comes from its structure, the fluid's from the fluid's step.
template <int D>
void Coupler<D>::step() {
  if (scheme_ == Coupling::Explicit)
    explicitStep();
  else
    implicitStep();
}

template <int D>
void Coupler<D>::startWindow(std::size_t k, double dt) {
  Window& w = windows_[k];
  Structure& s = *structures_[k];
  if (w.span > 0.0) {  // the last window's mean loads
    InterfaceLoads mean;
    for (std::size_t j = 0; j < w.impulseP.size(); ++j) {
      Vec3 p{}, v{};
      for (int d = 0; d < 3; ++d) {
        p[d] = w.impulseP[j][d] / w.span;
        v[d] = w.impulseV[j][d] / w.span;
      }
      mean.point.push_back(j);
      mean.position.push_back(w.position[j]);
      mean.pressure.push_back(p);
      mean.viscous.push_back(v);
    }
    s.setLoads(mean);
    w.applied = std::move(mean);
  }
  for (auto* acc : {&w.impulseP, &w.impulseV}) std::fill(acc->begin(), acc->end(), Vec3{});
  w.span = 0.0;
  w.t0 = s.time();
  s.interfaceState(w.s0);
  advanceSubcycled(k, w.every * dt);
  w.t1 = s.time();
  s.interfaceState(w.s1);
}

template <int D>
void Coupler<D>::advanceSubcycled(std::size_t k, double length) {
  Structure& s = *structures_[k];
  const double limit = s.stableDt();
  const int n = limit < length ? static_cast<int>(std::ceil(length / limit)) : 1;
  subcycles_[k] = n;
  for (int i = 0; i < n; ++i) s.advance(length / n);  // length / 1 == length exactly
}

template <int D>
void Coupler<D>::advanceStructures(double dt) {
  for (std::size_t k = 0; k < structures_.size(); ++k) {
    if (windows_[k].every > 1) {
      // Fluid sub-cycling: a new window once the fluid has caught up with
      // the structure (to a hundredth of a step).
      if (sim_->time() >= windows_[k].t1 - 0.01 * dt) startWindow(k, dt);
      continue;
    }
    advanceSubcycled(k, dt);
  }
}

template <int D>
void Coupler<D>::explicitStep() {
  // 1. Fluid: kick to v^{n+1/2}, continuity rate at x^n.
  const double dt = sim_->beginStep();
  // 2. Fluid: drift to x^{n+1} (the structure particles wait for 4).
  sim_->drift(sph::StructureDrift::Placed);
  {
    ScopeTimer timer{couplingSeconds_};
    // 3. Structures: t^n -> t^{n+1} under the loads gathered at t^n (set
    //    in 6 of the last step), sub-cycled in equal parts where a
    //    structure's stable dt is shorter than the fluid's.
    advanceStructures(dt);
    // 4. Exchange: the interface points' positions, velocities and ghost
    //    offsets at t^{n+1} onto the structure particles.
    placeStructures();
  }
  // 5. Fluid: evaluate at x^{n+1}, correct the density, kick to v^{n+1}.
  sim_->endStep();
  // 6. Exchange: the fluid's forces on the structure particles at t^{n+1},
  //    the structures' loads for the next step.
  ScopeTimer timer{couplingSeconds_};
  gatherLoads();
}

// Implicit coupling: the step repeated until the interface motion the fluid
// sees is the one the structures answer its loads with. With x the
// interface points' positions and velocities at t^{n+1}, F the fluid step
// (x -> loads) and S the structures' step from t^n (loads -> x), each
// iteration evaluates xt = S(F(x)) and relaxes x towards it.
template <int D>
void Coupler<D>::implicitStep() {
  // 0. Save the fluid and the structures at t^n.
  sph::Simulation<D>& sim = *sim_;
  typename sph::Simulation<D>::State fluidAtStart;
  sim.saveState(fluidAtStart);
  std::vector<Structure::State> atStart;
  for (const auto& s : structures_) atStart.push_back(s->saveState());
  const double dt = sim.nextDt();
  std::vector<double> x, xt, reference;
  {
    ScopeTimer timer{couplingSeconds_};
    // 1. Predictor: the structures advance under the loads of t^n (the
    //    explicit step's motion).
    advanceStructures(dt);
    interfaceVector(x);
    fixedPoint_->beginStep();
  }
  for (const auto& s : structures_)
    for (const Vec3& p : s->referencePoints())
      for (int d = 0; d < D; ++d) reference.push_back(p[d]);
  converged_ = false;
  for (iterations_ = 1;; ++iterations_) {
    // 2. Fluid step t^n -> t^{n+1} with the interface at x.
    if (iterations_ > 1) sim.restoreState(fluidAtStart);
    sim.beginStep();
    sim.drift(sph::StructureDrift::Placed);
    {
      ScopeTimer timer{couplingSeconds_};
      setInterfaceVector(x);
      placeState();
    }
    sim.endStep();
    // 3. Its loads; the structures step again from t^n under them.
    ScopeTimer timer{couplingSeconds_};
    gatherLoads();
    for (std::size_t k = 0; k < structures_.size(); ++k) structures_[k]->restoreState(atStart[k]);
    advanceStructures(dt);
    interfaceVector(xt);
    // 4. Converged (the positions' residual within the tolerance of the
    //    interface's displacement from its reference), or 5. relaxed: the
    //    next interface motion.
    if (fixedPoint_->finished(iterations_, D, reference, x, xt, converged_)) break;
  }
  fixedPoint_->endStep();
}

template <int D>
void Coupler<D>::save(Snapshot& s) const {
  sim_->saveState(s.fluid);
  s.structures.clear();
  for (const auto& st : structures_) s.structures.push_back(st->saveState());
  s.loads = loads_;
}

template <int D>
void Coupler<D>::restore(const Snapshot& s) {
  sim_->restoreState(s.fluid);
  for (std::size_t k = 0; k < structures_.size(); ++k)
    structures_[k]->restoreState(s.structures[k]);
  loads_ = s.loads;
}

template <int D>
void Coupler<D>::interfaceVector(std::vector<double>& x) {
  x.clear();
  for (std::size_t k = 0; k < structures_.size(); ++k) {
    structures_[k]->interfaceState(state_[k]);
    const InterfaceState& s = state_[k];
    for (std::size_t j = 0; j < s.position.size(); ++j) {
      for (int d = 0; d < D; ++d) x.push_back(s.position[j][d]);
      for (int d = 0; d < D; ++d) x.push_back(s.velocity[j][d]);
    }
  }
}

template <int D>
void Coupler<D>::setInterfaceVector(const std::vector<double>& x) {
  std::size_t i = 0;
  for (std::size_t k = 0; k < structures_.size(); ++k) {
    InterfaceState& s = state_[k];
    for (std::size_t j = 0; j < s.position.size(); ++j) {
      for (int d = 0; d < D; ++d) s.position[j][d] = x[i++];
      for (int d = 0; d < D; ++d) s.velocity[j][d] = x[i++];
    }
  }
}

template <int D>
void Coupler<D>::placeStructures() {
  if (structures_.empty()) return;
  for (std::size_t k = 0; k < structures_.size(); ++k) {
    const Window& w = windows_[k];
    if (w.every == 1) {
      structures_[k]->interfaceState(state_[k]);
      continue;
    }
    // Between the window's ends, linearly in time (t is the fluid's t^{n+1}).
    const double th = std::clamp((sim_->time() - w.t0) / (w.t1 - w.t0), 0.0, 1.0);
    InterfaceState& s = state_[k];
    s = w.s1;
    for (std::size_t j = 0; j < s.position.size(); ++j)
      for (int d = 0; d < 3; ++d) {
        s.position[j][d] = (1.0 - th) * w.s0.position[j][d] + th * w.s1.position[j][d];
        s.velocity[j][d] = (1.0 - th) * w.s0.velocity[j][d] + th * w.s1.velocity[j][d];
        s.ghost[j][d] = (1.0 - th) * w.s0.ghost[j][d] + th * w.s1.ghost[j][d];
      }
  }
  placeState();
}

template <int D>
void Coupler<D>::placeState() {
  sim_->placeStructure([&](sph::Particles<D>& p) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.isStructure(i)) continue;
      const InterfaceState& s = state_[static_cast<std::size_t>(p.group[i])];
      const std::size_t j = pointById_[static_cast<std::size_t>(p.id[i])];
      for (int d = 0; d < D; ++d) {
        p.x[d][i] = s.position[j][d];
        p.v[d][i] = s.velocity[j][d];
        p.ghost[d][i] = s.ghost[j][d];
      }
    }
  });
}

template <int D>
void Coupler<D>::gatherLoads() {
  if (structures_.empty()) return;
  collectLoads();
  for (std::size_t k = 0; k < structures_.size(); ++k) {
    const InterfaceLoads& e = exchange_[k];
    Window& w = windows_[k];
    if (w.every == 1) {
      structures_[k]->setLoads(e);
      continue;
    }
    // Sub-cycled: the window's impulse per point (the step's loads times
    // its dt; the initial loads count as none).
    const double dt = sim_->steps() > 0 ? sim_->lastDt() : 0.0;
    for (std::size_t i = 0; i < e.size(); ++i) {
      const std::size_t j = e.point[i];
      for (int d = 0; d < 3; ++d) {
        w.impulseP[j][d] += dt * e.pressure[i][d];
        w.impulseV[j][d] += dt * e.viscous[i][d];
      }
      w.position[j] = e.position[i];
    }
    w.span += dt;
    if (sim_->steps() == 0) {  // the initial loads
      structures_[k]->setLoads(e);
      w.applied = e;
    }
  }
}

template <int D>
void Coupler<D>::collectLoads() {
  const auto& P = sim_->particles();
  const auto& fp = sim_->structurePressureForce();
  const auto& fv = sim_->structureViscousForce();
  for (InterfaceLoads& e : exchange_) e.clear();
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (!P.isStructure(i)) continue;
    InterfaceLoads& e = exchange_[static_cast<std::size_t>(P.group[i])];
    Vec3 x{}, a{}, b{};
    for (int d = 0; d < D; ++d) {
      x[d] = P.x[d][i];
      a[d] = fp[d][i];
      b[d] = fv[d][i];
    }
    e.point.push_back(pointById_[static_cast<std::size_t>(P.id[i])]);
    e.position.push_back(x);
    e.pressure.push_back(a);
    e.viscous.push_back(b);
  }
  for (std::size_t k = 0; k < structures_.size(); ++k) {
    const InterfaceLoads& e = exchange_[k];
    BodyLoads& L = loads_[k];
    const Vec3 c = structures_[k]->loadReference();
    accumulateLoads(e.position, e.pressure, c, L.force_pressure, L.moment_pressure);
    accumulateLoads(e.position, e.viscous, c, L.force_viscous, L.moment_viscous);
    for (int d = 0; d < 3; ++d) {
      L.force[d] = L.force_pressure[d] + L.force_viscous[d];
      L.moment[d] = L.moment_pressure[d] + L.moment_viscous[d];
    }
  }
}

template class Coupler<2>;
template class Coupler<3>;

}  // namespace fsi
