#pragma once
/// \file Params.hpp
/// Parameter structs of a fluid simulation. They are plain aggregates: the
/// application fills them (from a case file), `validate()` checks them once,
/// and the library takes them by const reference.
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sph {

enum class KernelType { CubicSpline, WendlandC2 };

/// Which of the three ways of fixing the sound speed of eq. (2) was used.
struct SoundSpeedSpec {
  std::optional<double> c0;            ///< sound speed [m/s]
  std::optional<double> k0;            ///< Murnaghan bulk coefficient [Pa]
  std::optional<double> max_velocity;  ///< expected v_max [m/s]: c0 = 10 v_max
};

struct FluidParams {
  double rho0 = 1000.0;    ///< reference density [kg/m^3]
  double gamma = 7.0;      ///< Murnaghan exponent
  SoundSpeedSpec sound;    ///< exactly one member set
  double viscosity = 0.0;  ///< dynamic viscosity [Pa s] (MAT_NULL role)
  double q1 = 0.1;         ///< quadratic artificial-viscosity coefficient
  double q2 = 0.02;        ///< linear artificial-viscosity coefficient (0 is 0); the paper's: 1e-12
  /// Factor on the artificial viscosity (6)-(7) of pairs of a fluid and a
  /// boundary (wall, gate, structure) particle: 1 = as between fluid
  /// particles (the paper), 0 = none (walls then act through pressure and
  /// the laminar viscosity only: a free-slip wall at this resolution).
  double boundary_viscosity = 1.0;
};

/// Boundary particle treatment (NumericsParams::boundary).
enum class BoundaryType { Dynamic, Modified, Generalized };
struct NumericsParams {
  double spacing = 0.0;  ///< initial particle spacing dp [m]
  KernelType kernel = KernelType::CubicSpline;
  double h_factor = 1.3;   ///< smoothing length h = h_factor * dp
  double cfl = 0.2;        ///< Courant number on sound speed, velocity and force
  double max_dt = 0.0;     ///< upper bound on dt [s]; 0 = none
  int shepard_every = 30;  ///< Shepard density filter every N steps; 0 = off
  /// delta of the density diffusion term (Molteni & Colagrossi 2009, with
  /// the hydrostatic part removed as in Fourtakas et al. 2019) added to
  /// the continuity equation of fluid particles; 0 = off (the paper).
  double density_diffusion = 0.1;
  /// Wall and structure particles: dynamic (density from the continuity
  /// equation, the paper's) or modified dynamic (mDBC, English et al. 2022:
  /// density extrapolated from the fluid at each particle's ghost node) or
  /// the generalized wall (Adami, Hu & Adams 2012: pressure extrapolated
  /// from the fluid neighbours with the hydrostatic and inertial term).
  BoundaryType boundary = BoundaryType::Dynamic;
  double end_time = 0.0;  ///< simulated time [s]
};

/// A box in D dimensions (the unused z of 2D is ignored).
struct Box {
  std::array<double, 3> min{};
  std::array<double, 3> max{};
};

struct FluidBlock {
  Box box;
  bool hydrostatic = true;  ///< initial density from hydrostatic pressure below the block's top
};

/// Walls are boundary particles on a lattice of spacing dp.
struct WallSpec {
  /// Non-empty: the fluid's force on the wall's particles is summed
  /// (Simulation::structurePressureForce) and written as its loads.
  std::string name;
  enum class Shape {
    Tank,  ///< particles outside `box` (the inner, wetted volume), `layers` thick
    Block  ///< particles inside `box`, within `layers` of its surface (full if thick)
  };
  Shape shape = Shape::Tank;
  Box box;
  int layers = 3;
  bool open_top = true;  ///< Tank only: no lid
};

struct GateSpec {
  enum class Motion {
    Remove,  ///< gone at t = 0 (instantaneous dam break)
    Lift     ///< moved upward at `speed`
  };
  Box box;  ///< filled with wall particles; fluid inside it is not created
  Motion motion = Motion::Remove;
  double speed = 0.0;       ///< [m/s] for Lift
  double start_time = 0.0;  ///< Lift begins at this time [s]
};

struct ProbeSpec {
  enum class Type {
    Pressure,       ///< SPH-interpolated pressure at `position`
    SurfaceHeight,  ///< free-surface height at horizontal position `position` (x[, y])
    Front,          ///< largest x of connected fluid with height above `min_height`
    Velocity,       ///< SPH-interpolated fluid velocity at `position` (one column per axis)
    WallPressure    ///< the normal stress the fluid puts on a wall face at `position`
  };
  std::string name;
  Type type = Type::Pressure;
  std::array<double, 3> position{};
  double min_height = 0.0;  ///< Front: ignore fluid below this height
  /// WallPressure: radius of the face patch averaged over [m]; 0 = one dp.
  double radius = 0.0;
  /// Pressure, WallPressure (the sensors): cut-off of the first-order
  /// low-pass filter the every-step reading passes before its interval mean
  /// and maximum [Hz]; 0 = unfiltered.
  double filter_cutoff = 0.0;
};

/// A face of the domain box: its axis (0 = x, 1 = y, 2 = z) and side.
struct DomainFace {
  int axis = 0;
  bool upper = false;  ///< the max face (false: the min face)
  bool operator==(const DomainFace&) const = default;
};
/// "xmin", "xmax", "ymin", ... "zmax".
std::string faceName(const DomainFace& f);

struct OutputParams {
  double frame_interval = 0.0;  ///< [s]; 0 = only first and last frame
  double probe_interval = 0.0;  ///< [s]; 0 = every step
};

/// Everything needed to set up and run one case.
struct CaseParams {
  std::string name;
  int dimension = 2;
  FluidParams fluid;
  NumericsParams numerics;
  /// [m/s^2]; unset: 9.81 down the vertical axis, the last one (y in 2D, z
  /// in 3D). Read it through gravityVector().
  std::optional<std::array<double, 3>> gravity;
  std::vector<FluidBlock> fluid_blocks;
  std::vector<WallSpec> walls;
  std::vector<GateSpec> gates;
  std::optional<Box>
      domain;  ///< particles leaving it are removed; default: bounding box with margin
  /// Faces of the domain where fluid may leave (an open end, a weir): fluid
  /// leaving through them is counted as outflow, not lost, and is not
  /// guarded against. Requires `domain`.
  std::vector<DomainFace> outflow;
  std::vector<ProbeSpec> probes;
  OutputParams output;

  /// `gravity`, or its default for `dimension`.
  std::array<double, 3> gravityVector() const {
    if (gravity) return *gravity;
    std::array<double, 3> g{};
    g[dimension == 3 ? 2 : 1] = -9.81;
    return g;
  }
};

/// An interval of allowed values; an infinite bound is not mentioned in
/// messages.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  /// "> 0", ">= 0", "in (0, 1]", "in [1, 10]".
  std::string describe() const;
};

/// The allowed range of one numeric parameter, named by its case-file key
/// ("fluid.q1", "wall.layers"). This table is the one place the ranges are
/// written: validate() checks a CaseParams against it, and the case-file
/// reader checks each key against it at the key's line.
struct ParamRange {
  const char* key;
  Range range;
  /// The values the parameter takes in a case: one for a scalar, one per
  /// entry for a key of an array of tables, none where it does not apply
  /// (an unset option, a gate's speed unless it lifts).
  std::vector<double> (*values)(const CaseParams&);
  /// Why the range is what it is (the physical reason), for the message.
  const char* why = "";
};
const std::vector<ParamRange>& paramRanges();
/// The reason of a parameter's range ("" for a key the table lacks).
std::string_view paramReason(std::string_view key);
/// The range of `key`; throws sph::Error for a key the table lacks.
const Range& paramRange(std::string_view key);

/// The numerics presets. The parameter structs' defaults are the
/// recommended setup (docs/method.md: q1 = 0.1, q2 = 0.02, density
/// diffusion 0.1, Shepard every 30 steps, h = 1.3 dp, cubic spline, the
/// dynamic boundary), which every shipped validation case runs; the seed
/// paper's differs in two: no linear artificial viscosity (q2 = 1e-12) and
/// no density diffusion. A case file selects one with [numerics] setup.
enum class Setup { Recommended, Paper };
/// Sets the numerics keys the presets differ in (q2, density_diffusion).
void applySetup(CaseParams& p, Setup s);

/// Checks ranges (paramRanges()) and consistency; throws sph::Error naming
/// the parameter.
void validate(const CaseParams& p);

}  // namespace sph
