/// \file CaseSchemaStructures.cpp
/// The structures' and the run's sections of the case schema: body (with
/// its springs and prescribed motions), solid (with its prescribed groups
/// and probes), load_mesh, run, petsc. Regenerate the page after an edit:
///   build/apps/sphfsi-case-doc > docs/case-files.md
#include <fmt/format.h>

#include "CaseSchemaParts.hpp"

namespace fsi::schema::parts {

void addStructureSections(std::vector<Section>& s) {
  using T = Type;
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
}

}  // namespace fsi::schema::parts
