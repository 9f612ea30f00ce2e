#pragma once
/// \file Coupler.hpp
/// Two-way coupling of the SPH fluid (libsph) with structures (Structure.hpp:
/// rigid bodies on PETSc TS now).
///
/// Each structure's interface points are boundary particles of the fluid
/// (kind Structure). The coupled algorithm is Coupler::step(), explicit and
/// staggered: the fluid drifts, the structures advance under the fluid
/// loads of the last evaluation, their points' new positions and velocities
/// go to the fluid, the fluid evaluates and kicks, and its forces on the
/// points are the structures' loads for the next step.
///
/// Usage: Coupler<2> c(fluidCase, bodies); while (c.time() < tEnd) c.step();
#include <array>
#include <fsi/BodyParticles.hpp>
#include <fsi/ElasticStructure.hpp>
#include <fsi/RigidBody.hpp>
#include <fsi/RigidStructure.hpp>
#include <fsi/Structure.hpp>
#include <memory>
#include <optional>
#include <sph/Params.hpp>
#include <sph/Simulation.hpp>
#include <string>
#include <vector>

namespace fsi {

namespace detail {
struct FixedPoint;
}
struct StateBag;

/// Force and moment on a body, world frame, moment about its centre of mass.
struct BodyLoads {
  Vec3 force{}, moment{};
  Vec3 force_pressure{}, moment_pressure{};
  Vec3 force_viscous{}, moment_viscous{};
};

/// Time average of a body's loads over the steps added since the last
/// reset, each step's loads weighted by its dt: the impulse (and angular
/// impulse) over the interval divided by its length. A WCSPH force carries
/// acoustic noise at the step scale; sampling it every output interval
/// aliases that noise into the series, the average does not.
class LoadsAverage {
 public:
  void add(const BodyLoads& l, double dt) {
    auto acc = [dt](Vec3& s, const Vec3& v) {
      for (int d = 0; d < 3; ++d) s[d] += dt * v[d];
    };
    acc(sum_.force, l.force);
    acc(sum_.moment, l.moment);
    acc(sum_.force_pressure, l.force_pressure);
    acc(sum_.moment_pressure, l.moment_pressure);
    acc(sum_.force_viscous, l.force_viscous);
    acc(sum_.moment_viscous, l.moment_viscous);
    span_ += dt;
  }
  /// Length of the interval averaged [s]; 0 before the first add().
  double span() const { return span_; }
  /// The average; requires span() > 0.
  BodyLoads mean() const {
    BodyLoads m = sum_;
    for (Vec3* v : {&m.force, &m.moment, &m.force_pressure, &m.moment_pressure, &m.force_viscous,
                    &m.moment_viscous})
      for (double& x : *v) x /= span_;
    return m;
  }
  void reset() { *this = LoadsAverage(); }
  /// The sums as numbers (6 vectors, then the span), and back: a checkpoint.
  std::vector<double> sums() const {
    std::vector<double> s;
    for (const Vec3* v : {&sum_.force, &sum_.moment, &sum_.force_pressure, &sum_.moment_pressure,
                          &sum_.force_viscous, &sum_.moment_viscous})
      s.insert(s.end(), v->begin(), v->end());
    s.push_back(span_);
    return s;
  }
  void setSums(const std::vector<double>& s) {
    std::size_t i = 0;
    for (Vec3* v : {&sum_.force, &sum_.moment, &sum_.force_pressure, &sum_.moment_pressure,
                    &sum_.force_viscous, &sum_.moment_viscous})
      for (double& x : *v) x = i < s.size() ? s[i++] : 0.0;
    span_ = i < s.size() ? s[i] : 0.0;
  }

 private:
  BodyLoads sum_{};
  double span_ = 0.0;
};

template <int D>
class Coupler {
 public:
  /// The case's fluid with the given bodies as rigid structures, the
  /// given solids as elastic ones (structures bodyCount() .. after), and
  /// other structures (an external code's, fsi::Participant) last.
  Coupler(const sph::CaseParams& fluid, std::vector<BodySpec> bodies,
          std::vector<SolidSpec> solids = {}, std::vector<std::unique_ptr<Structure>> others = {});
  ~Coupler();
  Coupler(const Coupler&) = delete;
  Coupler& operator=(const Coupler&) = delete;

  /// One coupled step (the algorithm is written out in its definition):
  /// explicit staggered, or, when the solids ask for implicit coupling,
  /// sub-iterations of the step to a converged interface motion.
  void step();

  /// Implicit coupling: sub-iterations of the last step (1 when explicit),
  /// and whether they converged within the cap.
  int iterations() const { return iterations_; }
  bool converged() const { return converged_; }
  /// The last step's final interface residual relative to the interface
  /// displacement (0 when explicit).
  double residual() const;
  Coupling scheme() const { return scheme_; }

  double time() const { return sim_->time(); }
  /// A time the steps must land on (sph::Simulation::setStop).
  void setStop(double t) { sim_->setStop(t); }
  const sph::Simulation<D>& fluid() const { return *sim_; }
  std::size_t structureCount() const { return structures_.size(); }
  const Structure& structure(std::size_t k) const { return *structures_[k]; }
  Structure& structure(std::size_t k) { return *structures_[k]; }
  /// The bodies of the case file, structures 0 .. bodyCount()-1.
  std::size_t bodyCount() const { return specs_.size(); }
  const RigidBody& body(std::size_t k) const;
  const BodySpec& spec(std::size_t k) const { return specs_[k]; }
  /// The elastic solids, structures bodyCount() + k.
  std::size_t solidCount() const { return solidCount_; }
  const ElasticStructure& solid(std::size_t k) const;
  /// Resultant loads from the last rate evaluation (the ones the next
  /// advance uses), moments about the structure's loadReference().
  const BodyLoads& loads(std::size_t k) const { return loads_[k]; }
  /// The fluid's forces on structure k's points from the last evaluation.
  const InterfaceLoads& interfaceLoads(std::size_t k) const { return exchange_[k]; }
  /// The structure's interface points (its particles in the fluid at the start).
  std::size_t structureParticles(std::size_t k) const {
    return structures_[k]->referencePoints().size();
  }
  /// Structure advances per fluid step in the last step (> 1 where the
  /// structure's stable dt is below the fluid's).
  int subcycles(std::size_t k) const { return subcycles_[k]; }
  /// Wall time spent in the coupling (structure advance, exchanges) since
  /// construction [s].
  double couplingSeconds() const { return couplingSeconds_; }

  /// The fluid's and every structure's state, and the loads: restoring a
  /// snapshot puts the coupled problem back exactly (an external code's
  /// implicit iterations repeat a time window from one).
  struct Snapshot {
    typename sph::Simulation<D>::State fluid;
    std::vector<Structure::State> structures;
    std::vector<BodyLoads> loads;
  };
  void save(Snapshot& s) const;
  void restore(const Snapshot& s);

  /// Everything a restart needs, between steps: the fluid's particles and
  /// counters ("fluid/..."), each structure's saveState() ("structure/k"),
  /// the relaxation's factor and its reused IQN-ILS columns, and the fluid
  /// sub-cycling windows ("coupler/..."). resume() puts it into a coupler
  /// built from the same case (the neighbour grid is rebuilt from the
  /// particles, which a step leaves sorted by cell), after which the steps
  /// repeat the saved run's bit for bit. Throws fsi::Error (kind Input)
  /// when the bag is not of this case.
  void checkpoint(StateBag& bag) const;
  void resume(const StateBag& bag);

 private:
  void explicitStep();
  void implicitStep();
  void advanceStructures(double dt);
  /// Advances structure k by `length`, in equal parts where its stable dt
  /// is shorter.
  void advanceSubcycled(std::size_t k, double length);
  void placeStructures();
  /// The interface states in state_ onto the structure particles.
  void placeState();
  void gatherLoads();
  /// The fluid's forces of the last evaluation into exchange_ and loads_.
  void collectLoads();
  /// The interface points' positions and velocities, all structures, as one vector.
  void interfaceVector(std::vector<double>& x);
  void setInterfaceVector(const std::vector<double>& x);

  std::vector<BodySpec> specs_;
  std::vector<std::unique_ptr<Structure>> structures_;
  std::vector<BodyLoads> loads_;
  std::vector<InterfaceLoads> exchange_;  ///< per structure, the fluid's forces on its points
  std::vector<InterfaceState> state_;     ///< per structure, its points' kinematics
  std::vector<std::size_t> pointById_;    ///< interface point of each structure particle, by id
  std::vector<std::size_t> firstId_;      ///< per structure, the id of its first particle
  std::vector<int> subcycles_;
  std::size_t solidCount_ = 0;
  double couplingSeconds_ = 0.0;
  // Implicit coupling: the scheme, and its loop's test and relaxation.
  Coupling scheme_ = Coupling::Explicit;
  int iterations_ = 1;
  bool converged_ = true;
  std::unique_ptr<detail::FixedPoint> fixedPoint_;
  /// Fluid sub-cycling (SolidSpec::advance_every > 1): per structure, the
  /// window's length in fluid steps (1: none), its start and end times and
  /// interface states, and the loads' impulse over the window per point.
  struct Window {
    int every = 1;
    double t0 = 0.0, t1 = 0.0;
    InterfaceState s0, s1;
    std::vector<Vec3> impulseP, impulseV, position;
    double span = 0.0;
    InterfaceLoads applied;  ///< the loads set on the structure for this window
  };
  std::vector<Window> windows_;
  /// Starts structure k's window at t^n (the fluid's step dt): loads
  /// averaged over the last window, one advance over every * dt.
  void startWindow(std::size_t k, double dt);
  std::unique_ptr<sph::Simulation<D>> sim_;
};

}  // namespace fsi
