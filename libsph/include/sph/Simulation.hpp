#pragma once
/// \file Simulation.hpp
/// The weakly compressible SPH solver of the LS-DYNA fluid formulation.
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <sph/Eos.hpp>
#include <sph/NeighborGrid.hpp>
#include <sph/Params.hpp>
#include <sph/Particles.hpp>
#include <string>
#include <vector>

namespace sph {

/// Time-step limits of the last evaluation, each already multiplied by its
/// safety factor; dt is the smallest (and max_dt if set).
struct DtLimits {
  double sound = 0.0;    ///< CFL * h / (c_max + max |mu_ij|)
  double force = 0.0;    ///< CFL * sqrt(h / |a|_max)
  double viscous = 0.0;  ///< 0.125 h^2 / nu (infinite without viscosity)
  double cap = 0.0;      ///< numerics.max_dt (infinite if not set)
  double dt() const;
  const char* limiting() const;
};

/// The last particle removed for leaving the domain (id -1: none yet).
struct LostParticle {
  std::int64_t id = -1;
  std::int32_t kind = 0;           ///< sph::Kind as integer
  std::int32_t group = -1;         ///< its gate or structure (Particles::group)
  std::array<double, 3> x{}, v{};  ///< where it was and its velocity (may be NaN)
  double t = 0.0;                  ///< [s]
  /// The face it left through: 0 xmin, 1 xmax, 2 ymin, 3 ymax, 4 zmin,
  /// 5 zmax (the one it passed farthest), 6 none (its position was not
  /// finite).
  int face = 6;
};

/// Where the particles that left the domain went. Fluid through an outflow
/// face (CaseParams::outflow) is outflow; fluid leaving elsewhere is lost.
struct Departures {
  std::size_t lost_fluid = 0;
  std::size_t outflow_fluid = 0;
  double outflow_mass = 0.0;  ///< [kg; kg/m in 2D]
  /// Wall, gate and structure particles (a gate lifted out of the domain);
  /// lost_structure of them a body's or solid's interface particles.
  std::size_t lost_boundary = 0;
  std::size_t lost_structure = 0;
  std::array<std::size_t, 7> lost_by_face{};     ///< fluid lost, per LostParticle::face
  std::array<std::size_t, 6> outflow_by_face{};  ///< fluid out, per face
  LostParticle last_lost;                        ///< the last particle lost (not outflow)
  LostParticle last_structure;                   ///< the last structure particle removed
};

/// The name of LostParticle::face ("xmax"; "a non-finite position").
const char* departureFaceName(int face);

/// A simulation's state as named arrays: every particle field by its name
/// (Particles::forEachNamedField), the counters and the clocks. A
/// checkpoint holds them (libfsi writes them under "fluid/").
struct StateArrays {
  std::map<std::string, std::vector<double>> reals;
  std::map<std::string, std::vector<std::int64_t>> ints;
};

/// Global sums for checks and progress.
struct Diagnostics {
  std::size_t fluid_particles = 0;
  double fluid_mass = 0.0;
  double kinetic_energy = 0.0;  ///< of the fluid [J] (per metre in 2D)
  double max_speed = 0.0;       ///< of the fluid [m/s]
  std::size_t lost_fluid = 0;   ///< fluid particles removed for leaving the domain (not outflow)
  /// Fluid particles that left through an outflow face, and their mass.
  std::size_t outflow_fluid = 0;
  double outflow_mass = 0.0;
  /// Wall, gate and structure particles removed for leaving the domain (a
  /// gate lifted out of it, a body carried out of it).
  std::size_t lost_boundary = 0;
  /// Distance of the nearest fluid-boundary pair (fluid particle and wall,
  /// gate or structure particle) in the last rate evaluation [m]; infinite
  /// when no boundary particle has a fluid neighbour.
  double boundary_gap = 0.0;
  /// Penetration: rate evaluations (one a step) in which a fluid particle
  /// was nearer than kPenetrationGap dp to a boundary particle, i.e. had
  /// reached the wall's surface (boundary particles sit dp/2 inside it),
  /// and the nearest such approach of the run with its time.
  std::size_t penetrations = 0;
  double closest_gap = 0.0;   ///< [m], infinite if none
  double closest_time = 0.0;  ///< [s]
  LostParticle last_lost;     ///< the last particle removed for leaving the domain
};

/// Wall time of each phase of the steps taken so far [s] (`sphfsi bench`
/// prints them per particle-step).
/// The pair passes' times hold their buffer fills and pair loops.
struct StepTimes {
  double order = 0;      ///< removing particles that left the domain; sorting by cell
  double boundary = 0;   ///< the boundary model's densities (mDBC; nothing for dynamic)
  double pack = 0;       ///< packing the fields the pair passes read (with the EOS)
  double density = 0;    ///< the continuity pass at the start of the step
  double rates = 0;      ///< the full evaluation (forces, continuity)
  double shepard = 0;    ///< the Shepard filter's pass
  double integrate = 0;  ///< kicks, drift, density correction, gates
  double total() const { return order + boundary + pack + density + rates + shepard + integrate; }
};

namespace detail {
template <int D>
struct StepPhases;
}  // namespace detail

/// How drift() moves the structure particles (kind Structure).
enum class StructureDrift {
  WithVelocity,  ///< x += dt v like every other particle
  Placed         ///< left where they are: the caller places them (placeStructure)
};

/// A fluid particle nearer than this many dp to a boundary particle has
/// reached the boundary's surface: counted as a penetration (Diagnostics).
inline constexpr double kPenetrationGap = 0.5;

/// One simulation. Usage: construct from the validated parameters (this
/// builds the particles), then call step() until time() >= end_time.
///
/// Each step is a kick-drift-kick (velocity Verlet) update in which the
/// density is a configuration variable like the positions:
///   v^{n+1/2} = v^n + dt/2 a^n
///   x^{n+1}   = x^n + dt v^{n+1/2}
///   rho^{n+1} = rho^n + dt/2 [drho(x^n, v^{n+1/2}) + drho(x^{n+1}, v^{n+1/2})]
///   v^{n+1}   = v^{n+1/2} + dt/2 a(x^{n+1}, rho*)  with rho* = rho^n + dt drho(x^n, v^{n+1/2})
/// It costs one continuity pass and one full pass per step, is second
/// order, and for the acoustic modes it is the stable staggered leapfrog.
/// The Shepard filter runs every N steps.
///
/// Results do not depend on the number of OpenMP threads: each particle
/// sums over its own neighbours in a fixed order (gather form).
template <int D>
class Simulation {
 public:
  explicit Simulation(const CaseParams& params);
  /// With a given particle set (tests, external set-ups).
  Simulation(const CaseParams& params, Particles<D> particles);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// One step: beginStep(), drift(), endStep().
  void step();

  /// The step in its phases, for a coupler that places the structure
  /// particles itself between the drift and the evaluation:
  ///
  ///     const double dt = sim.beginStep();  // kick to v^{n+1/2}, continuity at x^n
  ///     sim.drift(sph::StructureDrift::Placed);  // x^{n+1}, rho*; time() is t^{n+1}
  ///     sim.placeStructure([&](sph::Particles<D>& p) { ... });  // x, v, ghost at t^{n+1}
  ///     sim.endStep();  // evaluate at x^{n+1}, correct rho, kick to v^{n+1}
  ///
  /// Each phase throws sph::Error when called out of this order.
  double beginStep();
  void drift(StructureDrift structure = StructureDrift::WithVelocity);
  /// Between drift() and endStep(): calls place(particles), which must set
  /// x, v (and ghost, for mDBC) of the particles of kind Structure and
  /// change nothing else.
  template <class Place>
  void placeStructure(Place&& place) {
    requirePhase(Phase::Drifted, "placeStructure");
    beforePlacement();
    place(pts_);
    afterPlacement();
  }
  void endStep();

  double time() const { return t_; }
  std::int64_t steps() const { return nsteps_; }
  /// The dt of the last step (of the one under way, between its phases).
  double lastDt() const { return dt_; }
  /// The dt the next step will use: the limits' (computed from the current
  /// rates), shortened so that a step lands exactly on the next stop (see
  /// setStop) and on end_time: a step that would pass it ends on it, and
  /// one that would leave less than itself before it takes half the time
  /// left (so no step is shorter than half the limit). A stop set at
  /// t + nextDt() is reached in one step: the limit may be stretched by
  /// 1e-12 of itself to cover the round-off of (t + dt) - t.
  double nextDt() const {
    const double dt = limits_.dt(), left = nextStop() - t_;
    if (!(left > 0.0)) return dt;
    if (dt * (1.0 + 1e-12) >= left) return left;
    return dt > 0.5 * left ? 0.5 * left : dt;
  }
  /// A time the steps must land on (a frame's time), in addition to
  /// end_time; one at a time, the next one set after it is reached.
  void setStop(double t) { stop_ = t; }
  const DtLimits& dtLimits() const { return limits_; }

  const Particles<D>& particles() const { return pts_; }
  const CellGrid<D>& grid() const { return grid_; }
  const Murnaghan& eos() const { return eos_; }
  const CaseParams& params() const { return params_; }
  double h() const { return h_; }
  const Box& domain() const { return domain_; }
  Diagnostics diagnostics() const;
  /// Fluid particles lost (removed for leaving the domain elsewhere than
  /// through an outflow face) so far, and the last particle lost (cheap,
  /// unlike diagnostics()).
  std::size_t lostFluid() const { return dep_.lost_fluid; }
  const LostParticle& lastLost() const { return dep_.last_lost; }
  /// Every particle removed so far, by where it went.
  const Departures& departures() const { return dep_; }
  /// Bytes held by particles, grid and per-thread buffers.
  std::size_t bytes() const;
  /// The phases' wall times since construction.
  const StepTimes& stepTimes() const { return times_; }
  /// The instruction set the pair loops run with ("avx512", "avx2",
  /// "sse2"; "native" in a -march=native build): see docs/performance.md.
  static const char* instructionSet();

  /// Everything a step reads that earlier steps wrote: the particles, the
  /// neighbour grid they are sorted on, the time and step count, the dt
  /// limits, the counters and the structure forces. restoreState() of a
  /// saved state makes the next steps repeat bit for bit (an implicit
  /// coupler iterates a step this way).
  struct State {
    Particles<D> particles;
    CellGrid<D> grid;
    double t = 0.0;
    std::int64_t steps = 0;
    DtLimits limits;
    Departures departures;
    std::size_t penetrations = 0;
    double gap = 0.0, closest = 0.0, closest_time = 0.0;
    std::array<std::vector<double>, D> fpress, fvisc;
  };
  /// Between steps only (throws sph::Error within one).
  void saveState(State& s) const;
  void restoreState(const State& s);
  /// The same as named arrays (a checkpoint): every particle field, the
  /// counters, the clocks and the structure forces. restoreState() of
  /// arrays checks each entry's presence and length, the particles' kinds,
  /// groups and ids, and that their positions are finite, inside the domain
  /// and sorted by cell (as a step leaves them); it throws sph::Error naming
  /// what is wrong, changing nothing. The neighbour grid is rebuilt.
  void saveState(StateArrays& out) const;
  void restoreState(const StateArrays& in);

  /// Fluid forces on the loaded particles (Particles::isLoaded: kind
  /// Structure, and the particles of a named [[wall]]) from the last rate
  /// evaluation, indexed like particles() and zero for the others
  /// [N; N/m in 2D]; empty when no particle is loaded: the
  /// pressure part, and the viscous part (artificial plus laminar). Each is minus the sum of the
  /// pair forces the particle exerts on its fluid neighbours (Newton's third law, term by term).
  const std::array<std::vector<double>, D>& structurePressureForce() const { return fpress_; }
  const std::array<std::vector<double>, D>& structureViscousForce() const { return fvisc_; }

 private:
  // The step's phases: step() runs them in their order; they are not a
  // library user's to call out of it. Tests reach them through
  // detail::StepPhases, which the library does not define.
  template <int>
  friend struct detail::StepPhases;
  /// Applies the Shepard density filter, eqs. (3)-(4), to the fluid now.
  void applyShepardFilter();
  /// Recomputes accelerations and density rates for the current state
  /// (first, with the modified boundary, the boundary densities).
  void computeRates();
  /// The boundary model's densities (mDBC; nothing for the dynamic
  /// boundary): see BoundaryModel.hpp.
  void applyBoundaryModel();

  /// Around placeStructure's callback: the structure particles'
  /// acceleration over the step from their velocities (Particles::a).
  void beforePlacement();
  void afterPlacement();
  /// Recomputes the density rates only (continuity with current velocities).
  void computeDensityRates();

  struct Impl;
  enum class Phase { Ready, Kicked, Drifted };
  void requirePhase(Phase want, const char* call) const;
  void init();
  void updateGates();

  CaseParams params_;
  Murnaghan eos_;
  double h_ = 0.0;
  Box domain_;
  Particles<D> pts_;
  CellGrid<D> grid_;
  double t_ = 0.0;
  std::int64_t nsteps_ = 0;
  DtLimits limits_;
  Departures dep_;
  double gap_ = 0.0;  // nearest fluid-boundary pair of the last evaluation
  std::size_t penetrations_ = 0;
  double closest_ = std::numeric_limits<double>::infinity(), closestTime_ = 0.0;
  std::array<std::vector<double>, D> fpress_, fvisc_;
  double nextStop() const {
    const double end = params_.numerics.end_time;
    return stop_ > t_ && stop_ < end ? stop_ : end;
  }
  double stop_ = 0.0;
  Phase phase_ = Phase::Ready;
  double dt_ = 0.0;  // of the step under way
  StepTimes times_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sph
