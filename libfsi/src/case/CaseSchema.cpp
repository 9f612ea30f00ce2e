/// \file CaseSchema.cpp
/// The case file's sections and keys. Edit here, then regenerate the page:
///   build/apps/sphfsi-case-doc > docs/case-files.md
#include <fmt/format.h>

#include <climits>
#include <fsi/CaseSchema.hpp>
#include <fsi/Validate.hpp>
#include <limits>
#include <stdexcept>

namespace fsi::schema {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr sph::Range kAny{};
constexpr sph::Range kPositive{0.0, kInf, true, false};
constexpr sph::Range kNonNegative{0.0, kInf, false, false};
/// The ranges are the libraries' (sph::paramRanges(), fsi::paramRanges()).
const sph::Range& lib(std::string_view key) { return sph::paramRange(key); }
const sph::Range& fsiRange(std::string_view key) { return fsi::paramRange(key); }

constexpr std::string_view kIntro =
    R"(A case is one TOML file. `sphfsi check CASE.toml` validates it without
running; every error names the file, line, column and key, and the command
exits with code 2 without writing anything. Unknown keys are errors (a typo
never silently falls back to a default). Units are SI throughout. The
vertical axis is the last one: y in 2D, z in 3D; gravity points along it by
default.

Examples: `data/cases/*.toml`. Every shipped validation case uses the
[recommended setup](method.md#the-recommended-setup) of the numerics keys;
the defaults below are the seed paper's where they differ from it. An
option that is not part of the seed paper says where it comes from.)";

}  // namespace

std::string_view intro() { return kIntro; }

namespace {

std::vector<Section> build() {
  using T = Type;
  std::vector<Section> s;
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
            "[method](method.md#boundaries)). Recommended `\"dynamic\"`; `\"mdbc\"` is not part "
            "of the seed paper and reads wall pressures low in the validation cases",
            kAny,
            {"dynamic", "mdbc"}},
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

**A `[[wall]]` gets no loads**, a `shape = "block"` obstacle included: the
fluid's force on it is not summed or written anywhere. For the force on an
obstacle, make it a `[[body]]` with every DOF fixed, as the column of
`data/cases/yeh_petroff3d.toml` is: `fixed = ["x", "y", "z", "rx", "ry",
"rz"]` in 3D, `fixed = ["x", "y", "rz"]` in 2D. It then stays where it is
and writes `loads/<name>.csv`.)"});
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
            "simulated time between rows of `probes.csv`, `diagnostics.csv` and the body loads; "
            "0 = every step. A loads row is the average over the interval",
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
else `sphfsi check` names the key; the face is the nearest such one. It is
a sample of the step it is written at, like every probe (not an average
over `probe_interval`). Use `"pressure"` probes at least one dp off walls,
for the pressure in the water.)"});
  s.push_back(
      {"body",
       true,
       "zero or more",
       "rigid bodies, two-way coupled",
       {
           {"name",
            T::String,
            "",
            "",
            "`[A-Za-z0-9_]+`, unique; the loads go to "
            "`loads/<name>.csv`",
            kAny,
            {},
            true},
           {"shape",
            T::Choice,
            "",
            "",
            "`\"box\"` (`min`, `max`) or `\"cylinder\"` (`centre`, `radius`; in 3D also "
            "`length` and `axis`; in 2D a disc)",
            kAny,
            {"box", "cylinder"},
            true},
           {"min", T::Vector, "", "m", "box: lower corner", kAny, {}, false, "`dimension`"},
           {"max", T::Vector, "", "m", "box: upper corner", kAny, {}, false, "`dimension`"},
           {"centre", T::Vector, "", "m", "cylinder: centre", kAny, {}, false, "`dimension`"},
           {"radius", T::Number, "", "m", "cylinder: radius", fsiRange("body.radius")},
           {"length", T::Number, "", "m", "cylinder in 3D: length along `axis`",
            fsiRange("body.length")},
           {"axis", T::Choice, "z", "", "cylinder in 3D: its axis", kAny, {"x", "y", "z"}},
           {"density", T::Number, "", "kg/m³",
            "density or mass, one of them: mass and inertia about the centre of mass follow "
            "from the shape",
            fsiRange("body.density")},
           {"mass", T::Number, "", "kg (kg/m in 2D)", "see density", fsiRange("body.mass")},
           {"layers", T::Integer, "3", "",
            "particle layers under the surface (the fluid sees them as boundary particles)",
            fsiRange("body.layers")},
           {"substeps", T::Integer, "1", "",
            "structure (RK4) steps per advance; the coupler sub-cycles on its own where a "
            "spring makes the body's stable step shorter than the fluid's",
            fsiRange("body.substeps")},
           {"fixed", T::Strings, "", "",
            "DOFs held at their initial value, from `\"x\"`, `\"y\"`, `\"z\"`, `\"rx\"`, "
            "`\"ry\"`, `\"rz\"` (rotations about the world axes). In 2D only `x`, `y`, `rz` "
            "exist"},
           {"spring", T::Tables, "", "",
            "springs on DOFs: [`[[body.spring]]`](#bodyspring-zero-or-more-per-body)"},
           {"prescribed", T::Tables, "", "",
            "DOFs that follow a law: "
            "[`[[body.prescribed]]`](#bodyprescribed-zero-or-more-per-body)"},
       },
       R"(Fluid sites inside a body are not created. The body's particles move rigidly
with it; each fluid step their pair forces from the fluid are summed into the
force and moment on the body, which the next step integrates (PETSc TS,
classical RK4 by default, options prefix `structure_`;
[method](method.md#rigid-bodies-and-coupling)).

Each body writes, during the run:

- `loads/<name>.csv`: `t, Fx, Fy, Fz, Mx, My, Mz`, the fluid's total force
  on the body [N in 3D, N/m in 2D] and its moment about the body's current
  centre of mass [N m in 3D, N m/m in 2D], world frame; then the same six
  with `_pressure` and `_viscous` suffixes (the viscous part is artificial
  plus laminar viscosity). The first row (t = 0) is the initial load; each
  later row is the time average over the steps since the previous row (the
  impulse over the interval divided by its length), stamped at the middle
  of the interval. In 2D `Fz`, `Mx` and `My` are 0.
- `loads/<name>.h5`: the same rows in HDF5 (`libfsi/src/io/LoadsH5.cpp`):
  one dataset `/loads` of 64-bit floats, shape (rows, 19), one row per CSV
  row and the columns in the CSV's order (t first), extensible in rows
  (chunks of 256 rows) and flushed after every row, so a running case can be
  read; its attribute `columns` is a fixed-length string holding the CSV's
  header, `t,Fx,Fy,...,Mz_viscous`. For example
  `h5dump -d /loads output/yeh_petroff3d/loads/column.h5`, or in Python
  `h5py.File(path)["loads"][:]`.
- `loads/<name>_motion.csv`: `t, x, y, z` (centre of mass [m]), `qw, qx, qy,
  qz` (orientation quaternion), `vx, vy, vz` [m/s], `wx, wy, wz` (angular
  velocity [rad/s]), the state at the row's time.

`scripts/plot_series.py RUN --body NAME` plots them.)"});
  s.push_back(
      {"body.spring",
       true,
       "zero or more per body",
       "",
       {
           {"dof",
            T::Choice,
            "",
            "",
            "the DOF it acts on",
            kAny,
            {kDofNames.begin(), kDofNames.end()},
            true},
           {"stiffness",
            T::Number,
            "",
            "N/m or N m/rad",
            "k",
            fsiRange("body.spring.stiffness"),
            {},
            true},
           {"damping", T::Number, "0", "N s/m or N m s/rad", "c", fsiRange("body.spring.damping")},
       },
       "The DOF also feels −k (u − u0) − c du/dt."});
  s.push_back({"body.prescribed",
               true,
               "zero or more per body",
               "",
               {
                   {"dof",
                    T::Choice,
                    "",
                    "",
                    "the DOF that follows the law",
                    kAny,
                    {kDofNames.begin(), kDofNames.end()},
                    true},
                   {"velocity", T::Number, "0", "m/s or rad/s", "V", kAny},
                   {"amplitude", T::Number, "0", "m or rad", "A", kAny},
                   {"frequency", T::Number, "0", "Hz", "f", fsiRange("body.prescribed.frequency")},
                   {"phase", T::Number, "0", "rad", "φ", kAny},
               },
               "u(t) − u0 = V t + A (sin(2π f t + φ) − sin φ)."});
  s.push_back(
      {"solid",
       true,
       "zero or more",
       "elastic solids (finite elements on PETSc), two-way coupled",
       {
           {"name",
            T::String,
            "",
            "",
            "`[A-Za-z0-9_]+`, unique among bodies and solids; names its outputs and its PETSc "
            "options prefix `<name>_`",
            kAny,
            {},
            true},
           {"mesh", T::String, "", "",
            "a Gmsh `.msh` file (path relative to the case file), triangles in 2D, tetrahedra "
            "in 3D, read through PETSc DMPlex; its physical groups of dimension `dimension` − 1 "
            "are the boundary groups, by name. Or give `shape`"},
           {"shape",
            T::Choice,
            "",
            "",
            "a generated mesh instead of `mesh`: `\"plate\"` (2D rectangle) or `\"box\"` (3D), "
            "from `min` to `max` in `elements` elements; its boundary groups are `xmin`, `xmax`, "
            "`ymin`, `ymax` (and `zmin`, `zmax` in 3D)",
            kAny,
            {"plate", "box"}},
           {"min",
            T::Vector,
            "",
            "m",
            "generated mesh: lower corner",
            kAny,
            {},
            false,
            "`dimension`"},
           {"max",
            T::Vector,
            "",
            "m",
            "generated mesh: upper corner",
            kAny,
            {},
            false,
            "`dimension`"},
           {"elements",
            T::Vector,
            "",
            "",
            "generated mesh: elements along each axis (integers)",
            kAny,
            {},
            false,
            "`dimension`"},
           {"order",
            T::Integer,
            "2",
            "",
            "element order: 2 (Quad9/Hex27 generated, Tri6/Tet10 from Gmsh) is free of bending "
            "locking; 1 (Quad4/Hex8, Tri3/Tet4) locks in bending and is for tests",
            {1.0, 2.0}},
           {"material",
            T::Choice,
            "neo_hookean",
            "",
            "`\"neo_hookean\"` (compressible), `\"st_venant_kirchhoff\"`, or `\"linear\"` "
            "(small strain)",
            kAny,
            {"neo_hookean", "st_venant_kirchhoff", "linear"}},
           {"youngs_modulus", T::Number, "", "Pa", "E", fsiRange("solid.youngs_modulus"), {}, true},
           {"poisson_ratio",
            T::Number,
            "",
            "",
            "ν, in [0, 0.5)",
            fsiRange("solid.poisson_ratio"),
            {},
            true},
           {"density",
            T::Number,
            "",
            "kg/m³",
            "ρs, reference configuration",
            fsiRange("solid.density"),
            {},
            true},
           {"rayleigh_mass", T::Number, "0", "1/s", "α of the damping C = α M + β K0",
            fsiRange("solid.rayleigh_mass")},
           {"rayleigh_stiffness", T::Number, "0", "s", "β of the damping",
            fsiRange("solid.rayleigh_stiffness")},
           {"spectral_radius", T::Number, "0.8", "",
            "generalized-α's ρ∞: 1 keeps every mode, 0 damps the unresolved ones fastest",
            fsiRange("solid.spectral_radius")},
           {"clamped", T::Strings, "", "", "boundary groups held fixed"},
           {"wetted",
            T::Strings,
            "",
            "",
            "boundary groups the fluid may touch: the interface particles fill the solid within "
            "`layers` dp of them",
            kAny,
            {},
            true},
           {"layers", T::Integer, "3", "", "interface particle layers under the wetted groups",
            fsiRange("solid.layers")},
           {"coupling",
            T::Choice,
            "explicit",
            "",
            "`\"explicit\"` (staggered, one structure solve per fluid step), or implicit "
            "sub-iterations of each step relaxed by `\"aitken\"` or `\"iqn_ils\"` (quasi-Newton "
            "with reuse); for light structures",
            kAny,
            {"explicit", "aitken", "iqn_ils"}},
           {"coupling_tolerance", T::Number, "1e-4", "",
            "implicit: the step is converged when the interface motion's residual is below this "
            "fraction of the interface's displacement",
            fsiRange("solid.coupling_tolerance")},
           {"coupling_iterations", T::Integer, "20", "",
            "implicit: the most sub-iterations per step", fsiRange("solid.coupling_iterations")},
           {"advance_every", T::Integer, "1", "",
            "explicit: the solid advances once per this many fluid steps (the fluid "
            "sub-cycles), under the loads averaged over the last such window, its interface "
            "moving linearly in time in between; its outputs are then its state at its own "
            "time, up to that many steps ahead of the fluid's",
            fsiRange("solid.advance_every")},
           {"prescribed", T::Tables, "", "",
            "groups with an imposed displacement: "
            "[`[[solid.prescribed]]`](#solidprescribed-zero-or-more-per-solid)"},
           {"probe", T::Tables, "", "",
            "points whose motion is written: "
            "[`[[solid.probe]]`](#solidprobe-zero-or-more-per-solid)"},
       },
       R"(The solid is total Lagrangian and geometrically nonlinear, 2D plane strain
(per metre of depth) or 3D, integrated by PETSc TS `alpha2` (generalized-α)
with Newton (SNES) and a direct LU solve; every solver option can be
changed under the prefix `<name>_`, e.g. `-gate_ts_alpha_radius 0.5`
([method](method.md#elastic-solids)). Fluid sites inside the solid are not
created. Its interface particles move with the elements (consistent map)
and their fluid forces reach the nodes through the same shape functions
(conservative map: total force and moment kept exactly).

Each solid writes, during the run:

- `loads/<name>.csv` and `.h5`: the fluid's total force and moment on the
  solid, as for a `[[body]]`, the moment about the centroid of its nodes in
  the reference configuration.
- `solids/<name>.csv`: `t`, `kinetic_energy` and `strain_energy` of the
  solid [J; J/m in 2D], then for each probe `<probe>_ux, _uy, _uz`
  (displacement [m]) and `<probe>_vx, _vy, _vz` (velocity [m/s]).
- `frames/<case>_<name>_NNNNNN.vtu`, listed in the run's `.pvd` as part 1,
  2, ... beside the particles (part 0): the deformed mesh with
  `displacement`, `velocity`, `green_lagrange_strain`, `cauchy_stress` and
  `von_mises`.)"});
  s.push_back({"solid.prescribed",
               true,
               "zero or more per solid",
               "",
               {
                   {"group", T::String, "", "", "the boundary group", kAny, {}, true},
                   {"displacement",
                    T::Vector,
                    "",
                    "m",
                    "u imposed at the end of the ramp",
                    kAny,
                    {},
                    true,
                    "`dimension`"},
                   {"ramp_time", T::Number, "0", "s",
                    "u rises as (1 − cos(π t / T)) / 2 over T; 0: imposed from the start",
                    fsiRange("solid.prescribed.ramp_time")},
               },
               ""});
  s.push_back(
      {"solid.probe",
       true,
       "zero or more per solid",
       "",
       {
           {"name", T::String, "", "", "`[A-Za-z0-9_]+`, unique in the solid", kAny, {}, true},
           {"position",
            T::Vector,
            "",
            "m",
            "reference position, inside the mesh",
            kAny,
            {},
            true,
            "`dimension`"},
       },
       ""});
  s.push_back(
      {"load_mesh",
       true,
       "zero or more",
       "the fluid's loads on a body as nodal forces on a structural mesh of it",
       {
           {"name",
            T::String,
            "",
            "",
            "`[A-Za-z0-9_]+`, unique; the history goes to `loads/<name>_nodal.csv` and `.h5`",
            kAny,
            {},
            true},
           {"mesh",
            T::String,
            "",
            "",
            "the body's structural mesh, in the case's coordinates and units (path relative to "
            "the case file): a CalculiX/Abaqus `.inp` (its `*NODE` and `*ELEMENT` blocks: CPS3, "
            "CPE3, CPS6, CPE6, CPS4, CPE4[R] in 2D; C3D4, C3D10, C3D8[R|I] in 3D) or a Gmsh "
            "`.msh` (format 2.2 or 4.1, ASCII), node numbers kept",
            kAny,
            {},
            true},
           {"body",
            T::String,
            "",
            "",
            "the `[[body]]` whose loads it receives: held fixed, or moving (the mesh rides with "
            "it)",
            kAny,
            {},
            true},
       },
       R"(Each interface particle of the body is tied to nodes of the mesh's boundary
(its nearest facet's corners and one corner on the inner side, with weights
that reproduce the particle's position), and its fluid force goes to them
with those weights: the nodal forces sum to the body's force, and their
moment about any point is its moment, to round-off. Loads land on corner
nodes of the boundary only.

Written during the run, one row per output time (`output.probe_interval`,
each the mean over the interval, like `loads/<body>.csv`):

- `loads/<name>_nodal.csv` and `.h5`: `t`, the body's resultant `Fx, Fy,
  Fz, Mx, My, Mz` (moment about its centre of mass), then `n<id>_x, n<id>_y`
  (and `_z` in 3D) for each loaded node (its number in the mesh file) [N;
  N/m in 2D]. Everything in the body's axes, which are the world's at
  t = 0 (and always, for a fixed body), on the reference mesh.

`sphfsi export-loads RUN --mesh MESH --format calculix` turns the history
into a CalculiX input fragment (`*AMPLITUDE` and `*CLOAD` per node and
direction; `--time T` for one instant as plain `*CLOAD`, for a static
step); see [the coupling API page](coupling-api.md#loads-for-other-tools).)"});
  s.push_back(
      {"run",
       false,
       "",
       "checkpoints and the run's guards",
       {
           {"checkpoint_steps", T::Integer, "0", "",
            "write a checkpoint every N steps; 0 = not by steps. `sphfsi run "
            "--checkpoint-every N` overrides it",
            fsiRange("run.checkpoint_steps")},
           {"checkpoint_seconds", T::Number, "1800", "s",
            "write a checkpoint every this many seconds of wall time; 0 = not by time. `sphfsi "
            "run --checkpoint-wall S` overrides it",
            fsiRange("run.checkpoint_seconds")},
           {"checkpoints_kept", T::Integer, "2", "",
            "how many of the newest checkpoints are kept (older ones are removed)",
            fsiRange("run.checkpoints_kept")},
           {"min_dt_ratio", T::Number, "1e-3", "",
            "the run stops (exit code 6) when dt falls below this fraction of the first step's: "
            "dt collapses when the flow is blowing up",
            fsiRange("run.min_dt_ratio")},
           {"max_lost_fraction", T::Number, "0.01", "",
            "the run stops (exit code 5) when more than this fraction of the fluid particles has "
            "left the domain (elsewhere than through an outflow face); 1 = never",
            fsiRange("run.max_lost_fraction")},
       },
       R"(Checkpoints go to `<output>/checkpoints/checkpoint_<step>.h5` (HDF5,
written to a temporary file and renamed, so each is complete or absent);
`sphfsi restart CHECKPOINT.h5` (or `sphfsi restart OUTPUT_DIR`, the newest)
continues the run in the same folder, appending to its outputs, bit for bit
as if it had not stopped. SIGINT and SIGTERM write a checkpoint and stop
(exit codes 130 and 143). Every step is checked for NaN or infinite
values, particles leaving the domain and a collapsing dt; a failure stops
the run with its own exit code and writes a checkpoint of the last good
state (see [checkpoint and restart](checkpoint-restart.md)).)"});
  s.push_back({"petsc",
               false,
               "",
               "",
               {
                   {"options", T::String, "", "",
                    "a string of PETSc options, e.g. `\"-structure_ts_type rk "
                    "-structure_ts_rk_type 3bs\"`; `sphfsi run --petsc \"...\"` adds more"},
               },
               ""});
  return s;
}

}  // namespace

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
