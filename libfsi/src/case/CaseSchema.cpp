/// \file CaseSchema.cpp
/// The case file's sections and keys: the fluid's here, the structures'
/// and the run's in CaseSchemaStructures.cpp. Edit them, then regenerate
/// the page:
///   build/apps/sphfsi-case-doc > docs/case-files.md
#include <fmt/format.h>

#include <climits>
#include <fsi/CaseSchema.hpp>
#include <limits>
#include <stdexcept>

#include "CaseSchemaParts.hpp"

namespace fsi::schema {

namespace {

using namespace parts;

constexpr std::string_view kIntro =
    R"(A case is one TOML file. `sphfsi check CASE.toml` validates it and builds
its whole set-up (particles, structures, load meshes) without running,
reporting it with the case's warnings; every error names the file, line,
column and key, and the command exits with code 2 without writing anything. Unknown keys are errors (a typo
never silently falls back to a default). Units are SI throughout. The
vertical axis is the last one: y in 2D, z in 3D; gravity points along it by
default.

Examples: `data/cases/*.toml`. The defaults below are the
[recommended setup](method.md#the-recommended-setup) of the numerics keys,
which every shipped validation case uses; `[numerics] setup = "paper"`
makes them the seed paper's where they differ. An option that is not part
of the seed paper says where it comes from.)";

}  // namespace

std::string_view intro() { return kIntro; }

namespace {

std::vector<Section> build() {
  std::vector<Section> s;
  parts::addFluidSections(s);
  parts::addStructureSections(s);
  return s;
}

}  // namespace

namespace parts {

/// The fluid's sections of the case schema: case, fluid, numerics,
/// physics, fluid_block, wall, gate, domain, output, probe.
void addFluidSections(std::vector<Section>& s) {
  using T = Type;
  s.push_back({"case",
               false,
               "required",
               "",
               {
                   {"name",
                    T::String,
                    "",
                    "",
                    "`[A-Za-z0-9_-]+`; names the output files; default output directory "
                    "`output/<name>`",
                    kAny,
                    {},
                    true},
                   {"dimension", T::Integer, "", "", "2 or 3", {2.0, 3.0}, {}, true},
               },
               ""});
  s.push_back(
      {"fluid",
       false,
       "",
       "",
       {
           {"density", T::Number, "1000", "kg/m³", "reference density ρ0", lib("fluid.density")},
           {"gamma", T::Number, "7", "", "Murnaghan exponent γ of p = k0((ρ/ρ0)^γ − 1)",
            lib("fluid.gamma")},
           {"sound_speed", T::Number, "", "m/s", "c0", lib("fluid.sound_speed")},
           {"bulk_modulus", T::Number, "", "Pa", "k0 of p = k0((ρ/ρ0)^γ − 1)",
            lib("fluid.bulk_modulus")},
           {"max_velocity", T::Number, "", "m/s", "expected v_max; then c0 = 10 v_max (eq. 2)",
            lib("fluid.max_velocity")},
           {"viscosity", T::Number, "0", "Pa s",
            "dynamic viscosity (the MAT_NULL role); discretised as the laminar term of Morris, "
            "Fox & Zhu, J. Comput. Phys. 136 (1997) 214–226 ([method](method.md#equations))",
            lib("fluid.viscosity")},
           {"q1", T::Number, "0.1", "",
            "quadratic artificial-viscosity coefficient (eq. 6); recommended 0.1", lib("fluid.q1")},
           {"q2", T::Number, "0.02", "",
            "linear artificial-viscosity coefficient (eq. 6): the recommended setup's 0.02; "
            "1e-12 (the seed paper's) with `numerics.setup = \"paper\"`",
            lib("fluid.q2")},
           {"boundary_viscosity", T::Number, "1", "",
            "factor on the artificial viscosity between a fluid particle and a boundary (wall, "
            "gate, body) particle; 1 = as between fluid particles (the seed paper), 0 = none. "
            "Not part of the seed paper: the `ViscoBoundFactor` of DualSPHysics (a parameter of "
            "its XML case, DualSPHysics user guide: a factor on the artificial viscosity between "
            "fluid and boundary particles). Recommended 1",
            lib("fluid.boundary_viscosity")},
       },
       R"(Exactly one of `sound_speed`, `bulk_modulus`, `max_velocity` is required;
the chosen c0 and k0 are printed at start. The defaults of `q1`/`q2` are
the recommended setup's (the seed paper: Q1 in 0.01–0.1, Q2 = 1e-12, which
`numerics.setup = "paper"` selects). Unlike LS-DYNA, **zero means zero**
here (LS-DYNA replaces 0 by its default 0.06).)"});
  s.push_back(
      {"numerics",
       false,
       "required",
       "",
       {
           {"setup",
            T::Choice,
            "recommended",
            "",
            "the numerics preset the keys below default to: `\"recommended\"` (the "
            "[recommended setup](method.md#the-recommended-setup), which every shipped "
            "validation case runs) or `\"paper\"` (the seed paper's: `fluid.q2` = 1e-12 and "
            "`density_diffusion` = 0); a key given explicitly overrides the preset",
            kAny,
            {"recommended", "paper"}},
           {"spacing",
            T::Number,
            "",
            "m",
            "initial particle spacing dp",
            lib("numerics.spacing"),
            {},
            true},
           {"kernel",
            T::Choice,
            "cubic_spline",
            "",
            "`\"cubic_spline\"` (LS-DYNA's, the seed paper's) or `\"wendland_c2\"` (Wendland, "
            "Adv. Comput. Math. 4 (1995) 389–396; the form with support 2h, see Dehnen & Aly, "
            "Mon. Not. R. Astron. Soc. 425 (2012) 1068–1082); support 2h. Recommended "
            "`\"cubic_spline\"`",
            kAny,
            {"cubic_spline", "wendland_c2"}},
           {"h_factor", T::Number, "1.3", "", "h = h_factor · dp. Recommended 1.3",
            lib("numerics.h_factor")},
           {"cfl", T::Number, "0.2", "",
            "dt = min(CFL h/(c_max + max\\|μ_ij\\|), CFL sqrt(h/\\|a\\|_max), 0.125 h²/ν, "
            "max_dt)",
            lib("numerics.cfl")},
           {"max_dt", T::Number, "0", "s",
            "upper bound on dt; 0 = none. This project's own: it only makes steps smaller than "
            "the stability limits above give (for output at a fixed step, or comparison with a "
            "fixed-step code), and changes no equation",
            lib("numerics.max_dt")},
           {"shepard_every", T::Integer, "30", "",
            "Shepard density filter (eqs. 3–4) on the fluid every N steps; 0 = off. Recommended "
            "30",
            lib("numerics.shepard_every")},
           {"density_diffusion", T::Number, "0.1", "",
            "δ of the density diffusion term added to the continuity equation of fluid "
            "particles, fluid neighbours only: Molteni & Colagrossi, Comput. Phys. Commun. 180 "
            "(2009) 861–872, with the hydrostatic part of the density difference removed as in "
            "Fourtakas, Domínguez, Vacondio & Rogers, Computers & Fluids 190 (2019) 346–361 "
            "([method](method.md#density-diffusion)). 0 = off (the seed paper's, "
            "`setup = \"paper\"`); the default is the recommended setup's 0.1",
            lib("numerics.density_diffusion")},
           {"boundary",
            T::Choice,
            "dynamic",
            "",
            "boundary particles of walls, gates and bodies: `\"dynamic\"` (the seed paper's: "
            "density from the continuity equation, never below ρ0) or `\"mdbc\"` (modified "
            "dynamic boundary, English et al., Computational Particle Mechanics 9 (2022) 1–15: "
            "each particle's density extrapolated, to first order, from the fluid around its "
            "mirror image through the wetted surface; ρ0 where no fluid is near; "
            "[method](method.md#boundaries)) or `\"generalized\"` (Adami, Hu & Adams, J. Comput. "
            "Phys. 231 (2012) 7057–7075: each particle's pressure extrapolated from its fluid "
            "neighbours with the hydrostatic and inertial term ρ (g − a) · r, never below 0; "
            "no gap between the water and the wall's face). Recommended `\"dynamic\"`; the "
            "others are not part of the seed paper",
            kAny,
            {"dynamic", "mdbc", "generalized"}},
           {"end_time", T::Number, "", "s", "simulated time", lib("numerics.end_time"), {}, true},
       },
       ""});
  s.push_back({"physics",
               false,
               "",
               "",
               {
                   {"gravity",
                    T::Vector,
                    "(0, −9.81) / (0, 0, −9.81)",
                    "m/s²",
                    "",
                    kAny,
                    {},
                    false,
                    "`dimension`"},
               },
               ""});
  s.push_back(
      {"fluid_block",
       true,
       "one or more",
       "",
       {
           {"min",
            T::Vector,
            "",
            "m",
            "lower corner; particles at min + (i + ½) dp",
            kAny,
            {},
            true,
            "`dimension`"},
           {"max",
            T::Vector,
            "",
            "m",
            "upper corner, above min in every component",
            kAny,
            {},
            true,
            "`dimension`"},
           {"hydrostatic", T::Boolean, "true", "",
            "true: initial density from the hydrostatic pressure below the block's top (inverse "
            "EOS); false: uniform ρ0"},
       },
       R"(Fluid sites inside a wall block, a gate, a body, or a tank's wall layers are
not created. Where the case has a tank, every block must lie inside a
tank's inner box: a block outside every tank, or reaching past the inside
of its tank (through a side, or above an open top), is an error naming the
block's `min` or `max` (`sphfsi check` says so before a run).)"});
  s.push_back(
      {"wall",
       true,
       "zero or more",
       "fixed boundary particles",
       {
           {"name", T::String, "", "",
            "`[A-Za-z0-9_]+`, unique among walls, bodies and solids: the fluid's loads on the "
            "wall go to `loads/<name>.csv` (below); unnamed walls get none",
            kAny},
           {"shape",
            T::Choice,
            "",
            "",
            "`\"tank\"`: particles outside the box (the wetted inner volume), `layers` thick; "
            "`\"block\"`: particles inside the box within `layers` of its surface (a solid "
            "obstacle)",
            kAny,
            {"tank", "block"},
            true},
           {"min", T::Vector, "", "m", "lower corner of the box", kAny, {}, true, "`dimension`"},
           {"max", T::Vector, "", "m", "upper corner of the box", kAny, {}, true, "`dimension`"},
           {"layers", T::Integer, "3", "",
            "the kernel support is 2h = 2.6 dp at the default h_factor, so 3 layers cover it",
            lib("wall.layers")},
           {"open_top", T::Boolean, "true", "", "tank only: no lid"},
       },
       R"(Wall particles carry density and pressure as `numerics.boundary` says; the
fluid feels them through eq. (5).

**Loads on a wall.** A named `[[wall]]` writes `loads/<name>.csv` and
`loads/<name>.h5` as a `[[body]]` does (the same columns: `t, Fx, Fy, Fz,
Mx, My, Mz`, then the `_pressure` and `_viscous` parts; each row the mean
since the last, stamped at the middle of its interval; the first row the
initial loads): the fluid's total force on the wall's particles, each the
sum of the pair forces of eq. (5) its fluid neighbours exert on it, the
same sums a body's loads are, and the moment about the centre of the
wall's box (`(min + max) / 2`). A tank's loads are those on its floor and
sides together; for the force on one obstacle, make it a `shape =
"block"` wall of its own. Naming a wall changes nothing else of the run:
its particles' density and the fluid's motion stay the same bit for bit.)"});
  s.push_back(
      {"gate",
       true,
       "zero or more",
       "",
       {
           {"min",
            T::Vector,
            "",
            "m",
            "lower corner of the box filled with boundary particles; "
            "fluid inside it is not created",
            kAny,
            {},
            true,
            "`dimension`"},
           {"max", T::Vector, "", "m", "upper corner", kAny, {}, true, "`dimension`"},
           {"motion",
            T::Choice,
            "remove",
            "",
            "`\"remove\"`: gone at t = 0, an instantaneous dam break; `\"lift\"`: moves upward",
            kAny,
            {"remove", "lift"}},
           {"speed", T::Number, "", "m/s", "lift speed; required for `\"lift\"`, only for it",
            lib("gate.speed")},
           {"start_time", T::Number, "0", "s", "the lift starts at this time; only for `\"lift\"`",
            lib("gate.start_time")},
       },
       R"(A lifted gate moves upward and is removed once it leaves the domain (the
run counts its particles in `lost_boundary` of `diagnostics.csv`).)"});
  s.push_back({"domain",
               false,
               "",
               "",
               {
                   {"min",
                    T::Vector,
                    "",
                    "m",
                    "lower corner of the neighbour grid; particles leaving it are removed and "
                    "counted (`lost_fluid` and `lost_boundary` of `diagnostics.csv`; the run's "
                    "summary reports both)",
                    kAny,
                    {},
                    true,
                    "`dimension`"},
                   {"max", T::Vector, "", "m", "upper corner", kAny, {}, true, "`dimension`"},
                   {"outflow", T::Strings, "[]", "",
                    "faces of the domain where fluid may leave (`\"xmin\"`, `\"xmax\"`, "
                    "`\"ymin\"`, `\"ymax\"`, `\"zmin\"`, `\"zmax\"`): an open end of a "
                    "channel, the downstream end of a floor the water runs off. Fluid leaving "
                    "through them is outflow (`outflow_fluid` of `diagnostics.csv`, the summary), "
                    "not lost, and not held against `run.max_lost_fraction`"},
               },
               R"(Default: the bounding box of all particles grown by 2h on every side, and
by its own height upward (room for splashes). Fluid leaving the domain
elsewhere than through an `outflow` face is lost: counted, and a run stops
when more than `run.max_lost_fraction` of it is lost (the message names the
face it left through and the wall nearest to where it left). A body's or
solid's interface particle leaving the domain stops the run: the domain
must hold the structure's motion.)"});
  s.push_back(
      {"output",
       false,
       "",
       "",
       {
           {"frame_interval", T::Number, "0", "s",
            "simulated time between particle frames; 0 = first and last only",
            lib("output.frame_interval")},
           {"probe_interval", T::Number, "0", "s",
            "simulated time between rows of `probes.csv`, `sensors.csv`, `diagnostics.csv` and "
            "the body loads; 0 = every step. A loads row is the average over the interval, a "
            "sensors row the interval's mean and maximum",
            lib("output.probe_interval")},
       },
       ""});
  s.push_back(
      {"probe",
       true,
       "zero or more",
       "",
       {
           {"name",
            T::String,
            "",
            "",
            "column name in `probes.csv`, `[A-Za-z0-9_]+`, unique",
            kAny,
            {},
            true},
           {"type",
            T::Choice,
            "",
            "",
            "`\"pressure\"`: Shepard-normalised SPH interpolation of the fluid pressure at "
            "`position` [Pa]; `\"velocity\"`: the same interpolation of the fluid velocity "
            "[m/s], written as the columns `<name>_vx`, `<name>_vy` (and `<name>_vz` in 3D); "
            "`\"surface_height\"`: top of the highest connected fluid particle within dp/2 "
            "(horizontally) of `position` [m]; `\"front\"`: largest x of connected fluid above "
            "`min_height`, plus dp/2 [m]; `\"wall_pressure\"`: the normal stress the fluid puts "
            "on a wall face at `position` [Pa] (below)",
            kAny,
            {"pressure", "surface_height", "front", "velocity", "wall_pressure"},
            true},
           {"position",
            T::Vector,
            "",
            "m",
            "pressure, velocity: the point (`dimension` numbers); wall_pressure: a point on a "
            "wall's wetted face or within dp of it in the fluid (`dimension` numbers); "
            "surface_height: the horizontal coordinates (`dimension` − 1 numbers); not for front",
            kAny,
            {},
            false,
            "`dimension` or `dimension` − 1"},
           {"min_height", T::Number, "0", "m", "front only: ignore fluid below this height",
            lib("probe.min_height")},
           {"radius", T::Number, "0", "m",
            "wall_pressure only: radius of the face patch averaged over (a sensor's radius); 0 = "
            "one dp",
            lib("probe.radius")},
           {"filter_cutoff", T::Number, "0", "Hz",
            "pressure and wall_pressure only (the sensors): cut-off frequency of the first-order "
            "low-pass filter each step's reading passes before the interval mean and maximum of "
            "`sensors.csv` (the sensor's bandwidth); 0 = unfiltered. `probes.csv` keeps the "
            "unfiltered sample",
            lib("probe.filter_cutoff")},
       },
       R"("Connected" fluid has at least two other fluid particles within 1.5 dp, so
isolated droplets do not count. A probe with no fluid to measure (no fluid
particle within 2h of a pressure or velocity probe) writes `nan`.

A pressure or velocity probe inside a `[[body]]` or a `shape = "block"`
wall is an error naming its `position`: there is no fluid there to read.

**Pressure on a wall: `wall_pressure`.** A `"pressure"` probe sums over
the fluid particles within 2h of its point; boundary particles do not
enter, so near a wall it reads a truncated kernel sum (much of its support
lies in the wall, and the Shepard normalisation turns what is left into a
one-sided average of the fluid beside the point), and what it reads there
depends on the gap the boundary model keeps between the water and the
wall. A `"wall_pressure"` probe reads what the wall carries instead: the
pressure part of the fluid's pair forces (eq. 5) on the wall particles
behind a patch of the face (those within `radius` of the probe along the
face, through all the wall's layers), their component along the face's
normal summed and divided by the patch's area (its first-layer particles
times dp in 2D, dp² in 3D). It is the momentum the water and the wall
exchange there, whatever the boundary model, and the same sum the body
loads are; in a settled tank it reads ρ g × depth at the face
(`Hydrostatic.WallPressureProbesReadTheHydrostaticPressure`). Its
`position` must lie on the wetted face of a `[[wall]]` (a tank's inner
face, a block's outer face; not a gate) or within dp of it in the fluid,
else `sphfsi check` names the key; the face is the nearest such one. Use
`"pressure"` probes at least one dp off walls, for the pressure in the
water.

**Sensors: `sensors.csv`.** `probes.csv` holds each probe's sample at
the step its row is written at. The `"pressure"` and `"wall_pressure"`
probes are also sensors, read at the end of every step and written to
`sensors.csv` once per `output.probe_interval` as `<name>_mean`, the time
average of the readings over the interval (each weighted by its step's
length), and `<name>_max`, the largest of them: what an experiment's
sensor gives when it is logged at the interval's rate, and peaks that a
sample every interval would miss. A row is stamped at the middle of its
interval, like the loads; the first (t = 0) is the initial reading. With
`filter_cutoff` the readings first pass a first-order low-pass filter,
y' = (x − y) / τ with τ = 1 / (2π f_c), integrated exactly over each step
(a step in the pressure reaches 1 − e^(−t/τ) of its height after t); the
filter starts at the first reading, and a step without one (`nan`, a dry
`"pressure"` probe) restarts it at the next. The impulse of the pressure
over a window, ∫ p dt, is the sum of `<name>_mean` times the interval
over the window's rows, exactly: the means are the readings' time
averages.)"});
}

}  // namespace parts

double Key::number() const {
  if (dflt.empty()) throw std::logic_error(fmt::format("schema: key '{}' has no default", name));
  return std::stod(std::string(dflt));
}

const std::vector<Section>& sections() {
  static const std::vector<Section> all = build();
  return all;
}

const Section* section(std::string_view name) {
  for (const Section& s : sections())
    if (s.name == name) return &s;
  return nullptr;
}

const Key* key(const Section& s, std::string_view name) {
  for (const Key& k : s.keys)
    if (k.name == name) return &k;
  return nullptr;
}

}  // namespace fsi::schema
