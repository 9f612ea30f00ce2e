// Tests of the case-file reader (apps/CaseFile.cpp): values of valid files,
// bodies, shipped cases and geometry checks (the classes of user error:
// test_casefile_errors.cpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "CaseFileTestUtil.hpp"

namespace {

using namespace casetest;

// A complete 2D case that uses every key once (or its alternative).
constexpr std::string_view kFull2D = R"([case]
name = "dambreak2d"
dimension = 2

[fluid]
density = 998.2
gamma = 7.5
max_velocity = 2.5
viscosity = 1.0e-3
q1 = 0.2
q2 = 0.01

[numerics]
spacing = 0.01
kernel = "wendland_c2"
h_factor = 1.5
cfl = 0.25
max_dt = 1e-4
shepard_every = 20
boundary = "mdbc"
end_time = 1.5

[physics]
gravity = [0.5, -9.81]

[[fluid_block]]
min = [0.0, 0.0]
max = [1.2, 0.6]
hydrostatic = false

[[wall]]
shape = "tank"
min = [0.0, 0.0]
max = [3.22, 1.8]
layers = 4
open_top = false

[[wall]]
shape = "block"
min = [2.0, 0.0]
max = [2.2, 0.2]

[[gate]]
min = [1.2, 0.0]
max = [1.25, 0.7]
motion = "lift"
speed = 1.5
start_time = 0.1

[[gate]]
min = [2.4, 0.0]
max = [2.45, 0.7]

[domain]
min = [-0.1, -0.2]
max = [3.5, 2.5]

[output]
frame_interval = 0.05
probe_interval = 0.001

[[probe]]
name = "p1"
type = "pressure"
position = [3.22, 0.16]

[[probe]]
name = "h_gauge"
type = "surface_height"
position = [2.5]

[[probe]]
name = "front"
type = "front"
min_height = 0.01
)";

// The smallest valid 2D case, the base of the error tests.

TEST(CaseFile, Full2DFile) {
  const sph::CaseParams p = parseCase(kFull2D, kFile);
  EXPECT_EQ(p.name, "dambreak2d");
  EXPECT_EQ(p.dimension, 2);

  EXPECT_DOUBLE_EQ(p.fluid.rho0, 998.2);
  EXPECT_DOUBLE_EQ(p.fluid.gamma, 7.5);
  EXPECT_FALSE(p.fluid.sound.c0.has_value());
  EXPECT_FALSE(p.fluid.sound.k0.has_value());
  ASSERT_TRUE(p.fluid.sound.max_velocity.has_value());
  EXPECT_DOUBLE_EQ(*p.fluid.sound.max_velocity, 2.5);
  EXPECT_DOUBLE_EQ(p.fluid.viscosity, 1.0e-3);
  EXPECT_DOUBLE_EQ(p.fluid.q1, 0.2);
  EXPECT_DOUBLE_EQ(p.fluid.q2, 0.01);

  EXPECT_DOUBLE_EQ(p.numerics.spacing, 0.01);
  EXPECT_EQ(p.numerics.kernel, sph::KernelType::WendlandC2);
  EXPECT_DOUBLE_EQ(p.numerics.h_factor, 1.5);
  EXPECT_DOUBLE_EQ(p.numerics.cfl, 0.25);
  EXPECT_DOUBLE_EQ(p.numerics.max_dt, 1e-4);
  EXPECT_EQ(p.numerics.shepard_every, 20);
  EXPECT_EQ(p.numerics.boundary, sph::BoundaryType::Modified);
  EXPECT_DOUBLE_EQ(p.numerics.end_time, 1.5);

  EXPECT_DOUBLE_EQ(p.gravityVector()[0], 0.5);
  EXPECT_DOUBLE_EQ(p.gravityVector()[1], -9.81);
  EXPECT_EQ(p.gravityVector()[2], 0.0);

  ASSERT_EQ(p.fluid_blocks.size(), 1U);
  EXPECT_DOUBLE_EQ(p.fluid_blocks[0].box.min[0], 0.0);
  EXPECT_DOUBLE_EQ(p.fluid_blocks[0].box.max[0], 1.2);
  EXPECT_DOUBLE_EQ(p.fluid_blocks[0].box.max[1], 0.6);
  EXPECT_EQ(p.fluid_blocks[0].box.min[2], 0.0);
  EXPECT_EQ(p.fluid_blocks[0].box.max[2], 0.0);
  EXPECT_FALSE(p.fluid_blocks[0].hydrostatic);

  ASSERT_EQ(p.walls.size(), 2U);
  EXPECT_EQ(p.walls[0].shape, sph::WallSpec::Shape::Tank);
  EXPECT_DOUBLE_EQ(p.walls[0].box.max[0], 3.22);
  EXPECT_DOUBLE_EQ(p.walls[0].box.max[1], 1.8);
  EXPECT_EQ(p.walls[0].layers, 4);
  EXPECT_FALSE(p.walls[0].open_top);
  EXPECT_EQ(p.walls[1].shape, sph::WallSpec::Shape::Block);
  EXPECT_DOUBLE_EQ(p.walls[1].box.min[0], 2.0);
  EXPECT_DOUBLE_EQ(p.walls[1].box.max[1], 0.2);
  EXPECT_EQ(p.walls[1].layers, 3);  // default

  ASSERT_EQ(p.gates.size(), 2U);
  EXPECT_EQ(p.gates[0].motion, sph::GateSpec::Motion::Lift);
  EXPECT_DOUBLE_EQ(p.gates[0].box.min[0], 1.2);
  EXPECT_DOUBLE_EQ(p.gates[0].box.max[1], 0.7);
  EXPECT_DOUBLE_EQ(p.gates[0].speed, 1.5);
  EXPECT_DOUBLE_EQ(p.gates[0].start_time, 0.1);
  EXPECT_EQ(p.gates[1].motion, sph::GateSpec::Motion::Remove);  // default
  EXPECT_EQ(p.gates[1].speed, 0.0);
  EXPECT_EQ(p.gates[1].start_time, 0.0);

  ASSERT_TRUE(p.domain.has_value());
  EXPECT_DOUBLE_EQ(p.domain->min[0], -0.1);
  EXPECT_DOUBLE_EQ(p.domain->min[1], -0.2);
  EXPECT_DOUBLE_EQ(p.domain->max[0], 3.5);
  EXPECT_DOUBLE_EQ(p.domain->max[1], 2.5);

  EXPECT_DOUBLE_EQ(p.output.frame_interval, 0.05);
  EXPECT_DOUBLE_EQ(p.output.probe_interval, 0.001);

  ASSERT_EQ(p.probes.size(), 3U);
  EXPECT_EQ(p.probes[0].name, "p1");
  EXPECT_EQ(p.probes[0].type, sph::ProbeSpec::Type::Pressure);
  EXPECT_DOUBLE_EQ(p.probes[0].position[0], 3.22);
  EXPECT_DOUBLE_EQ(p.probes[0].position[1], 0.16);
  EXPECT_EQ(p.probes[1].name, "h_gauge");
  EXPECT_EQ(p.probes[1].type, sph::ProbeSpec::Type::SurfaceHeight);
  EXPECT_DOUBLE_EQ(p.probes[1].position[0], 2.5);
  EXPECT_EQ(p.probes[1].position[1], 0.0);
  EXPECT_EQ(p.probes[2].name, "front");
  EXPECT_EQ(p.probes[2].type, sph::ProbeSpec::Type::Front);
  EXPECT_DOUBLE_EQ(p.probes[2].min_height, 0.01);
}

TEST(CaseFile, Valid3DFile) {
  constexpr std::string_view text = R"(
[case]
name = "tank-3d_v2"
dimension = 3

[fluid]
bulk_modulus = 5.7e4

[numerics]
spacing = 2       # an integer where a float is wanted
kernel = "cubic_spline"
end_time = 0.5

[[fluid_block]]
min = [0, 0, 0]
max = [0.5, 0.4, 0.3]

[[wall]]
shape = "tank"
min = [0.0, 0.0, 0.0]
max = [1.6, 0.6, 0.6]

[[probe]]
name = "h"
type = "surface_height"
position = [0.8, 0.3]

[[probe]]
name = "p"
type = "pressure"
position = [1.6, 0.3, 0.05]
)";
  const sph::CaseParams p = parseCase(text, kFile);
  EXPECT_EQ(p.name, "tank-3d_v2");
  EXPECT_EQ(p.dimension, 3);
  ASSERT_TRUE(p.fluid.sound.k0.has_value());
  EXPECT_DOUBLE_EQ(*p.fluid.sound.k0, 5.7e4);
  EXPECT_FALSE(p.fluid.sound.c0.has_value());
  EXPECT_FALSE(p.fluid.sound.max_velocity.has_value());
  EXPECT_EQ(p.numerics.spacing, 2.0);
  EXPECT_EQ(p.numerics.kernel, sph::KernelType::CubicSpline);
  EXPECT_DOUBLE_EQ(p.numerics.end_time, 0.5);
  // Default gravity points down the last axis.
  EXPECT_EQ(p.gravityVector()[0], 0.0);
  EXPECT_EQ(p.gravityVector()[1], 0.0);
  EXPECT_DOUBLE_EQ(p.gravityVector()[2], -9.81);
  ASSERT_EQ(p.fluid_blocks.size(), 1U);
  EXPECT_EQ(p.fluid_blocks[0].box.min[2], 0.0);
  EXPECT_DOUBLE_EQ(p.fluid_blocks[0].box.max[2], 0.3);
  EXPECT_TRUE(p.fluid_blocks[0].hydrostatic);
  ASSERT_EQ(p.walls.size(), 1U);
  EXPECT_DOUBLE_EQ(p.walls[0].box.max[2], 0.6);
  EXPECT_TRUE(p.walls[0].open_top);
  ASSERT_EQ(p.probes.size(), 2U);
  EXPECT_DOUBLE_EQ(p.probes[0].position[0], 0.8);
  EXPECT_DOUBLE_EQ(p.probes[0].position[1], 0.3);
  EXPECT_EQ(p.probes[0].position[2], 0.0);
  EXPECT_DOUBLE_EQ(p.probes[1].position[2], 0.05);
  EXPECT_FALSE(p.domain.has_value());
}

TEST(CaseFile, DefaultsComeFromParams) {
  const sph::CaseParams p = parseCase(kMinimal2D, kFile);
  const sph::CaseParams d;
  const sph::FluidParams fd;
  const sph::NumericsParams nd;
  EXPECT_EQ(p.fluid.rho0, fd.rho0);
  EXPECT_EQ(p.fluid.gamma, fd.gamma);
  EXPECT_EQ(p.fluid.viscosity, fd.viscosity);
  EXPECT_EQ(p.fluid.q1, fd.q1);
  EXPECT_EQ(p.fluid.q2, fd.q2);
  ASSERT_TRUE(p.fluid.sound.c0.has_value());
  EXPECT_DOUBLE_EQ(*p.fluid.sound.c0, 20.0);
  EXPECT_EQ(p.numerics.kernel, nd.kernel);
  EXPECT_EQ(p.numerics.h_factor, nd.h_factor);
  EXPECT_EQ(p.numerics.cfl, nd.cfl);
  EXPECT_EQ(p.numerics.max_dt, nd.max_dt);
  EXPECT_EQ(p.numerics.shepard_every, nd.shepard_every);
  EXPECT_EQ(p.numerics.boundary, sph::BoundaryType::Dynamic);
  EXPECT_EQ(nd.boundary, sph::BoundaryType::Dynamic);  // the paper's boundary unless asked
  EXPECT_EQ(p.gravity, d.gravity);
  EXPECT_EQ(p.output.frame_interval, 0.0);
  EXPECT_EQ(p.output.probe_interval, 0.0);
  EXPECT_TRUE(p.walls.empty());
  EXPECT_TRUE(p.gates.empty());
  EXPECT_TRUE(p.probes.empty());
  EXPECT_FALSE(p.domain.has_value());
}

TEST(CaseFile, LoadCaseReadsAFile) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("sphfsi_test_casefile_" + std::to_string(::getpid()) + ".toml");
  {
    std::ofstream out(path);
    out << kFull2D;
  }
  const sph::CaseParams p = loadCase(path.string());
  std::filesystem::remove(path);
  EXPECT_EQ(p.name, "dambreak2d");
  EXPECT_EQ(p.probes.size(), 3U);
}

TEST(CaseFile, LoadCaseOnMissingFile) {
  const std::string path = "/nonexistent/dir/case.toml";
  try {
    loadCase(path);
    FAIL() << "no error";
  } catch (const CaseError& e) {
    EXPECT_CONTAINS(e.what(), "/nonexistent/dir/case.toml: error: cannot open case file");
  }
  try {
    loadCase(SPHFSI_SOURCE_DIR "/tests");
    FAIL() << "no error";
  } catch (const CaseError& e) {
    EXPECT_CONTAINS(e.what(), "/tests: error: cannot open case file: it is a directory");
  }
}

// The files in tests/integration/bad_cases/ with the substring (listed in its
// README.md) that their message must contain.
TEST(CaseFile, BadCaseFiles) {
  struct Case {
    const char* file;
    const char* expected;
  };
  const Case cases[] = {
      {"unknown_key.toml", "unknown_key.toml:11:1: error: unknown key 'numerics.spacng'"},
      {"wrong_type.toml",
       "wrong_type.toml:12:11: error: key 'numerics.spacing': expected a "
       "number, got a string"},
      {"out_of_range.toml",
       "out_of_range.toml:15:7: error: key 'numerics.cfl': must be in (0, "
       "1], got 1.5"},
      {"syntax_error.toml",
       "syntax_error.toml:12:10: error: Error while parsing key-value pair: expected "
       "'=', saw '1'"},
      {"missing_key.toml",
       "missing_key.toml:10:1: error: missing key 'numerics.end_time' (simulated time [s])"},
      {"solid_bad_mesh.toml", "solid_bad_mesh.toml:15:8: error: key 'solid[0].mesh': mesh file '"},
      {"solid_unknown_group.toml",
       "solid_unknown_group.toml:22:12: error: key 'solid[0].clamped': the mesh has no boundary "
       "group \"top\" (its groups: xmax, xmin, ymax, ymin)"},
  };
  for (const Case& c : cases) {
    const std::string path =
        std::string(SPHFSI_SOURCE_DIR "/tests/integration/bad_cases/") + c.file;
    try {
      loadCase(path);
      ADD_FAILURE() << "no error for " << path;
    } catch (const CaseError& e) {
      EXPECT_CONTAINS(e.what(), c.expected);
    }
  }
}

}  // namespace

namespace {

TEST(CaseFile, BodiesAndPetscOptions) {
  const std::string text = appended(kMinimal2D, R"(
[petsc]
options = "-structure_ts_type rk"

[[body]]
name = "box"
shape = "box"
min = [0.5, 0.2]
max = [0.7, 0.3]
density = 500.0
fixed = ["x", "rz"]

[[body.spring]]
dof = "y"
stiffness = 100.0
damping = 2.0

[[body]]
name = "drum"
shape = "cylinder"
centre = [1.5, 0.3]
radius = 0.05
mass = 3.0

[[body.prescribed]]
dof = "x"
velocity = 0.1
)");
  const auto c = fsi::parseFullCase(text, "t.toml");
  EXPECT_EQ(c.petsc_options, "-structure_ts_type rk");
  ASSERT_EQ(c.bodies.size(), 2u);
  const auto& b = c.bodies[0];
  EXPECT_EQ(b.name, "box");
  EXPECT_DOUBLE_EQ(b.box.max[1], 0.3);
  EXPECT_DOUBLE_EQ(b.density, 500.0);
  EXPECT_EQ(b.dofs[0].mode, fsi::Dof::Mode::Fixed);
  EXPECT_EQ(b.dofs[5].mode, fsi::Dof::Mode::Fixed);
  EXPECT_EQ(b.dofs[1].mode, fsi::Dof::Mode::Spring);
  EXPECT_DOUBLE_EQ(b.dofs[1].stiffness, 100.0);
  EXPECT_DOUBLE_EQ(b.dofs[1].damping, 2.0);
  const auto& d = c.bodies[1];
  EXPECT_EQ(d.shape, fsi::BodySpec::Shape::Cylinder);
  EXPECT_DOUBLE_EQ(d.radius, 0.05);
  ASSERT_TRUE(d.mass.has_value());
  EXPECT_DOUBLE_EQ(*d.mass, 3.0);
  EXPECT_EQ(d.dofs[0].mode, fsi::Dof::Mode::Prescribed);
  EXPECT_DOUBLE_EQ(d.dofs[0].law.velocity, 0.1);
}

TEST(CaseFile, BadBodies) {
  auto err = [](const std::string& body) {
    try {
      fsi::parseFullCase(appended(kMinimal2D, body), "t.toml");
    } catch (const fsi::CaseError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string head =
      "\n[[body]]\nname = \"b\"\nshape = \"box\"\nmin = [0, 0]\nmax = [1, 1]\n";
  EXPECT_CONTAINS(err(head), "missing key 'body[0].density'");
  EXPECT_CONTAINS(err(head + "density = 1.0\nmass = 2.0\n"),
                  "key 'body[0].mass': give density or mass");
  EXPECT_CONTAINS(err(head + "density = 1.0\nfixed = [\"rx\"]\n"),
                  "key 'body[0].fixed': \"rx\" is not a degree of freedom in 2D");
  EXPECT_CONTAINS(err(head + "density = 1.0\nfixed = [\"w\"]\n"),
                  "key 'body[0].fixed': must be one of");
  EXPECT_CONTAINS(err(head + "density = 1.0\nradius = 0.1\n"),
                  "key 'body[0].radius': only allowed when shape = \"cylinder\"");
  EXPECT_CONTAINS(err(head + "density = 1.0\nlayrs = 2\n"), "unknown key 'body[0].layrs'");
  EXPECT_CONTAINS(err(head + "density = 1.0\n[[body.spring]]\ndof = \"y\"\n"),
                  "missing key 'body[0].spring[0].stiffness'");
  EXPECT_CONTAINS(err("\n[petsc]\noption = \"-x\"\n"), "unknown key 'petsc.option'");
}

}  // namespace

namespace {

// Validation predicts, it does not fit: every shipped validation case runs
// the one recommended numerics setup (docs/method.md), unchanged between
// cases. A case tuned on its own fails here.
TEST(ShippedCases, ValidationCasesRunTheRecommendedSetup) {
  const char* cases[] = {"dambreak2d",     "dambreak2d_fine", "wetbed2d",
                         "hydrostatic2d",  "buchner2d",       "dambreak3d",
                         "floating_box2d", "submerged_box2d", "submerged_cylinder2d",
                         "yeh_petroff3d",  "lobovsky3d"};
  for (const char* name : cases) {
    SCOPED_TRACE(name);
    const sph::CaseParams p =
        loadCase(std::string(SPHFSI_SOURCE_DIR) + "/data/cases/" + name + ".toml");
    EXPECT_EQ(p.numerics.boundary, sph::BoundaryType::Dynamic);
    EXPECT_EQ(p.fluid.q1, 0.1);
    EXPECT_EQ(p.fluid.q2, 0.02);
    EXPECT_EQ(p.fluid.boundary_viscosity, 1.0);
    EXPECT_EQ(p.numerics.density_diffusion, 0.1);
    EXPECT_EQ(p.numerics.shepard_every, 30);
    EXPECT_EQ(p.numerics.h_factor, 1.3);
    EXPECT_EQ(p.numerics.kernel, sph::KernelType::CubicSpline);
    EXPECT_EQ(p.numerics.cfl, 0.2);
    EXPECT_EQ(p.numerics.max_dt, 0.0);
    // c0 >= 10 v_max (eq. 2) is the case's physics: given as max_velocity.
    EXPECT_TRUE(p.fluid.sound.max_velocity.has_value());
  }
}

}  // namespace

namespace {

constexpr std::string_view kTank =
    "[[wall]]\nshape = \"tank\"\nmin = [0.0, 0.0]\nmax = [1.0, 0.6]\n";

// Geometry that cannot be what the user meant is an error naming the key:
// fluid outside every tank, fluid taller than (or through the side of) its
// tank, a point probe inside a body or a block wall.
TEST(CaseFile, GeometryThatCannotBeMeant) {
  const std::string ok = appended(kMinimal2D, kTank);
  EXPECT_NO_THROW(fsi::parseCase(ok, kFile));

  const std::string outside =
      appended(replaced(replaced(kMinimal2D, "min = [0.0, 0.0]", "min = [2.0, 0.0]"),
                        "max = [1.0, 0.5]", "max = [2.5, 0.5]"),
               kTank);
  EXPECT_CONTAINS(errorOf(outside), at(outside, "min = [2.0") +
                                        "1: error: key 'fluid_block[0].min': the block [2, 0] "
                                        "to [2.5, 0.5] lies outside every tank [[wall]]");
  const std::string taller =
      appended(replaced(kMinimal2D, "max = [1.0, 0.5]", "max = [1.0, 0.8]"), kTank);
  EXPECT_CONTAINS(errorOf(taller), at(taller, "max = [1.0, 0.8]") +
                                       "1: error: key 'fluid_block[0].max': the block [0, 0] to "
                                       "[1, 0.8] reaches past the inside of wall[0]");

  const std::string body = appended(ok,
                                    "[[body]]\nname = \"box\"\nshape = \"box\"\nmin = [0.4, 0.1]\n"
                                    "max = [0.6, 0.3]\ndensity = 500.0\n"
                                    "[[probe]]\nname = \"p\"\ntype = \"pressure\"\n"
                                    "position = [0.5, 0.2]\n");
  EXPECT_CONTAINS(errorOf(body), at(body, "position = [0.5, 0.2]") +
                                     "1: error: key 'probe[0].position': the probe 'p' lies "
                                     "inside the body 'box'");
  const std::string block = appended(ok,
                                     "[[wall]]\nshape = \"block\"\nmin = [0.4, 0.0]\n"
                                     "max = [0.6, 0.3]\n"
                                     "[[probe]]\nname = \"v\"\ntype = \"velocity\"\n"
                                     "position = [0.5, 0.1]\n");
  EXPECT_CONTAINS(errorOf(block), "key 'probe[0].position': the probe 'v' lies inside wall[1]");
}

// A box that is not a whole number of spacings is built rounded (its
// particles fill the nearest whole number from its min): a warning at its
// max key's line says where its face ends up; whole numbers say nothing.
TEST(CaseFile, ABoxOffTheLatticeIsAWarningNamingWhereItsFaceIsBuilt) {
  const std::string ok = appended(kMinimal2D, kTank);
  EXPECT_TRUE(fsi::parseFullCase(ok, kFile).warnings.empty());
  // dp = 0.02: a tank 1.01 m long is 50.5 spacings, built 51 (1.02 m); a
  // block 0.49 m tall is 24.5, built 25 (0.5 m). 0.2 dp off is said too.
  const std::string off = replaced(replaced(ok, "max = [1.0, 0.6]", "max = [1.01, 0.604]"),
                                   "max = [1.0, 0.5]", "max = [1.0, 0.49]");
  const fsi::Case c = fsi::parseFullCase(off, kFile);
  ASSERT_EQ(c.warnings.size(), 3u);
  EXPECT_CONTAINS(c.warnings[0], at(off, "max = [1.0, 0.49]") +
                                     "1: warning: key 'fluid_block[0].max': the block ([0, 0] to "
                                     "[1, 0.49]): its y extent 0.49 m is 24.5 spacings of dp = "
                                     "0.02 m; its particles fill 25, so its face at y = 0.49 m is "
                                     "built at 0.5 m (+0.5 dp)");
  EXPECT_CONTAINS(c.warnings[1], at(off, "max = [1.01, 0.604]") +
                                     "1: warning: key 'wall[0].max': the tank's inside");
  EXPECT_CONTAINS(c.warnings[1], "its x extent 1.01 m is 50.5 spacings");
  EXPECT_CONTAINS(c.warnings[1], "built at 1.02 m (+0.5 dp)");
  EXPECT_CONTAINS(c.warnings[2], "its y extent 0.604 m is 30.2 spacings");
  EXPECT_CONTAINS(c.warnings[2], "built at 0.6 m (-0.2 dp)");
  // Round-off is not a warning: 0.3 / 0.02 is 14.999999999999998.
  EXPECT_TRUE(fsi::parseFullCase(replaced(ok, "max = [1.0, 0.5]", "max = [0.3, 0.5]"), kFile)
                  .warnings.empty());
}

}  // namespace
