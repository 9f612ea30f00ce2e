#include <chrono>
#include <cmath>
#include <fsi/Coupler.hpp>
#include <fsi/Error.hpp>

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
                    std::vector<SolidSpec> solids)
    : specs_(std::move(bodies)) {
  for (const BodySpec& b : specs_) structures_.push_back(makeRigidStructure<D>(b, fluid));
  for (const SolidSpec& s : solids) {
    if (s.solid.mesh.dim != D)
      throw Error("solid '" + s.solid.name + "': its mesh is " + std::to_string(s.solid.mesh.dim) +
                  "D in a " + std::to_string(D) + "D case");
    structures_.push_back(std::make_unique<ElasticStructure>(s, fluid.numerics.spacing));
  }
  sph::Particles<D> P = particlesWithBodies<D>(fluid, specs_, structures_);
  // Ids are 0..N-1 in push order: the structure particles come last, each
  // structure's in its point order.
  pointById_.assign(P.size(), 0);
  std::size_t first = P.size();
  for (const auto& s : structures_) first -= s->referencePoints().size();
  for (const auto& s : structures_)
    for (std::size_t j = 0; j < s->referencePoints().size(); ++j) pointById_[first++] = j;
  sim_ = std::make_unique<sph::Simulation<D>>(fluid, std::move(P));
  loads_.assign(structures_.size(), BodyLoads{});
  exchange_.resize(structures_.size());
  state_.resize(structures_.size());
  subcycles_.assign(structures_.size(), 1);
  gatherLoads();
}

template <int D>
Coupler<D>::~Coupler() = default;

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
  // 1. Fluid: kick to v^{n+1/2}, continuity rate at x^n.
  const double dt = sim_->beginStep();
  // 2. Fluid: drift to x^{n+1} (the structure particles wait for 4).
  sim_->drift(sph::StructureDrift::Placed);
  {
    ScopeTimer timer{couplingSeconds_};
    // 3. Structures: t^n -> t^{n+1} under the loads gathered at t^n (set
    //    in 6 of the last step), sub-cycled in equal parts where a
    //    structure's stable dt is shorter than the fluid's.
    for (std::size_t k = 0; k < structures_.size(); ++k) {
      Structure& s = *structures_[k];
      const double limit = s.stableDt();
      const int n = limit < dt ? static_cast<int>(std::ceil(dt / limit)) : 1;
      subcycles_[k] = n;
      if (n == 1)
        s.advance(dt);
      else
        for (int i = 0; i < n; ++i) s.advance(dt / n);
    }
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

template <int D>
void Coupler<D>::placeStructures() {
  if (structures_.empty()) return;
  for (std::size_t k = 0; k < structures_.size(); ++k) structures_[k]->interfaceState(state_[k]);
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
    structures_[k]->setLoads(e);
  }
}

template class Coupler<2>;
template class Coupler<3>;

}  // namespace fsi
