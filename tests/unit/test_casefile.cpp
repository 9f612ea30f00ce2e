// Tests of the case-file reader (apps/CaseFile.cpp): values of valid files and
// the position, key and wording of every class of user error.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "CaseFile.hpp"

namespace {

using sphfsi::app::CaseError;
using sphfsi::app::loadCase;
using sphfsi::app::parseCase;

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
constexpr std::string_view kMinimal2D = R"([case]
name = "base"
dimension = 2

[fluid]
sound_speed = 20.0

[numerics]
spacing = 0.02
end_time = 1.0

[[fluid_block]]
min = [0.0, 0.0]
max = [1.0, 0.5]
)";

constexpr const char* kFile = "t.toml";

/// `text` with the first occurrence of `from` replaced by `to` (which must exist).
std::string replaced(std::string_view text, std::string_view from, std::string_view to) {
  std::string s(text);
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << "test bug: '" << from << "' not in the text";
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

/// `text` plus `extra` at its end.
std::string appended(std::string_view text, std::string_view extra) {
  return std::string(text) + std::string(extra);
}

/// 1-based line of the first occurrence of `what` in `text` (0 if absent).
int lineOf(std::string_view text, std::string_view what) {
  const auto pos = text.find(what);
  if (pos == std::string_view::npos) return 0;
  int line = 1;
  for (std::size_t i = 0; i < pos; ++i) line += text[i] == '\n' ? 1 : 0;
  return line;
}

/// "t.toml:LINE:" with the line of `what`.
std::string at(std::string_view text, std::string_view what) {
  return std::string(kFile) + ":" + std::to_string(lineOf(text, what)) + ":";
}

/// The message of the CaseError thrown by parsing `text` ("" and a failure if none).
std::string errorOf(const std::string& text) {
  try {
    parseCase(text, kFile);
  } catch (const CaseError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a CaseError: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return {};
}

#define EXPECT_CONTAINS(haystack, needle)                          \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) \
      << "  message: " << (haystack) << "\n  lacks:   " << (needle)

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

TEST(CaseFile, SyntaxError) {
  const std::string text = replaced(kMinimal2D, "end_time = 1.0", "end_time = ");
  const std::string msg = errorOf(text);
  EXPECT_CONTAINS(msg, at(text, "end_time = ") + "12: error: ");
  EXPECT_CONTAINS(msg, "expected value");

  // toml++'s own errors, such as a redefined table, use the same format.
  const std::string dup = appended(kMinimal2D, "[numerics]\ncfl = 0.1\n");
  EXPECT_CONTAINS(errorOf(dup), at(dup, "[numerics]\ncfl") + "1: error: ");
  // Control characters in toml++'s descriptions are escaped: one line per message.
  const std::string tru = appended(kMinimal2D, "hydrostatic = tru\n");
  const std::string msg2 = errorOf(tru);
  EXPECT_CONTAINS(msg2, at(tru, "hydrostatic") + "18: error: ");
  EXPECT_EQ(msg2.find('\n'), std::string::npos) << msg2;
}

TEST(CaseFile, UnknownTopLevelKey) {
  const std::string text = appended(kMinimal2D, "\n[numerik]\ncfl = 0.1\n");
  EXPECT_CONTAINS(errorOf(text), at(text, "[numerik]") +
                                     "2: error: unknown key 'numerik' at top level (known: case, "
                                     "fluid, numerics, physics, fluid_block, wall, gate, domain, "
                                     "output, probe, body, petsc)");
  const std::string bare = "title = \"x\"\n" + std::string(kMinimal2D);
  EXPECT_CONTAINS(errorOf(bare), "t.toml:1:1: error: unknown key 'title' at top level");
}

TEST(CaseFile, UnknownNestedKey) {
  const std::string text = replaced(kMinimal2D, "end_time = 1.0", "end_time = 1.0\nspacng = 0.01");
  EXPECT_CONTAINS(errorOf(text),
                  at(text, "spacng") +
                      "1: error: unknown key 'numerics.spacng' in [numerics] (known: spacing, "
                      "kernel, h_factor, cfl, max_dt, shepard_every, density_diffusion, "
                      "boundary, end_time)");
  // A misspelt required key is reported as unknown, not as missing.
  const std::string typo = replaced(kMinimal2D, "spacing", "spacng");
  EXPECT_CONTAINS(errorOf(typo), "unknown key 'numerics.spacng' in [numerics]");
  // Of several unknown keys the first in the file is reported (toml++ sorts keys).
  const std::string two = replaced(kMinimal2D, "spacing = 0.02", "zz = 1\nspacing = 0.02\naa = 2");
  EXPECT_CONTAINS(errorOf(two), at(two, "zz") + "1: error: unknown key 'numerics.zz'");
  // A sub-table of a known table is an unknown key of that table.
  const std::string sub = appended(kMinimal2D, "[fluid.extra]\nx = 1\n");
  EXPECT_CONTAINS(errorOf(sub),
                  at(sub, "[fluid.extra]") + "8: error: unknown key 'fluid.extra' in [fluid]");
}

TEST(CaseFile, UnknownKeyInArrayEntry) {
  const std::string text =
      appended(kMinimal2D,
               "[[wall]]\nshape = \"tank\"\nmin = [0, 0]\nmax = [2, 1]\n"
               "[[wall]]\nshape = \"block\"\nmin = [0, 0]\nmax = [2, 1]\n"
               "[[wall]]\nshape = \"block\"\nmin = [0, 0]\nmax = [2, 1]\nlayrs = 2\n");
  EXPECT_CONTAINS(errorOf(text), at(text, "layrs") +
                                     "1: error: unknown key 'wall[2].layrs' in [[wall]] (known: "
                                     "shape, min, max, layers, open_top)");
}

TEST(CaseFile, WrongType) {
  const std::string text = replaced(kMinimal2D, "spacing = 0.02", "spacing = \"0.02\"");
  EXPECT_CONTAINS(errorOf(text), at(text, "spacing") +
                                     "11: error: key 'numerics.spacing': expected a number, got "
                                     "a string");
  // A float where an integer is wanted.
  const std::string flt = replaced(kMinimal2D, "dimension = 2", "dimension = 2.0");
  EXPECT_CONTAINS(errorOf(flt), at(flt, "dimension") +
                                    "13: error: key 'case.dimension': expected an integer, got a "
                                    "floating-point number");
  const std::string sh =
      replaced(kMinimal2D, "end_time = 1.0", "end_time = 1.0\nshepard_every = 1e1");
  EXPECT_CONTAINS(errorOf(sh), at(sh, "shepard_every") +
                                   "17: error: key 'numerics.shepard_every': expected an "
                                   "integer, got a floating-point number");
  const std::string boolean = appended(kMinimal2D, "hydrostatic = 1\n");
  EXPECT_CONTAINS(errorOf(boolean), at(boolean, "hydrostatic") +
                                        "15: error: key 'fluid_block[0].hydrostatic': expected a "
                                        "boolean, got an integer");
  const std::string str = replaced(kMinimal2D, "name = \"base\"", "name = base_2");
  EXPECT_CONTAINS(errorOf(str), at(str, "name") + "8: error: ");  // not a TOML value at all
  const std::string kernel = replaced(kMinimal2D, "end_time = 1.0", "end_time = 1.0\nkernel = 2");
  EXPECT_CONTAINS(errorOf(kernel), "key 'numerics.kernel': expected a string, got an integer");
  // Tables and arrays of tables.
  const std::string tbl = "fluid = 3\n" + replaced(kMinimal2D, "[fluid]\nsound_speed = 20.0", "");
  EXPECT_CONTAINS(errorOf(tbl),
                  at(tbl, "fluid = 3") + "9: error: key 'fluid': expected a table, got an integer");
  const std::string aot = replaced(kMinimal2D, "[[fluid_block]]", "[fluid_block]");
  EXPECT_CONTAINS(errorOf(aot), at(aot, "[fluid_block]") +
                                    "1: error: key 'fluid_block': expected an array of tables "
                                    "([[fluid_block]]), got a table");
  const std::string probe = "probe = [1]\n" + std::string(kMinimal2D);
  EXPECT_CONTAINS(errorOf(probe), "key 'probe[0]': expected a table, got an integer");
  // Arrays hold numbers only.
  const std::string elem = replaced(kMinimal2D, "max = [1.0, 0.5]", "max = [1.0, \"0.5\"]");
  EXPECT_CONTAINS(errorOf(elem), at(elem, "max = [") +
                                     "13: error: key 'fluid_block[0].max[1]': expected a number, "
                                     "got a string");
  const std::string notArr = replaced(kMinimal2D, "max = [1.0, 0.5]", "max = 1.0");
  EXPECT_CONTAINS(errorOf(notArr), "key 'fluid_block[0].max': expected an array of numbers");
  const std::string date = appended(kMinimal2D, "[output]\nframe_interval = 1979-05-27\n");
  EXPECT_CONTAINS(errorOf(date), "key 'output.frame_interval': expected a number, got a date");
}

TEST(CaseFile, OutOfRange) {
  const std::string cfl = replaced(kMinimal2D, "end_time = 1.0", "end_time = 1.0\ncfl = 1.5");
  EXPECT_CONTAINS(errorOf(cfl),
                  at(cfl, "cfl") + "7: error: key 'numerics.cfl': must be in (0, 1], got 1.5");
  const std::string dim = replaced(kMinimal2D, "dimension = 2", "dimension = 4");
  EXPECT_CONTAINS(errorOf(dim),
                  at(dim, "dimension") + "13: error: key 'case.dimension': must be 2 or 3, got 4");
  const std::string sp = replaced(kMinimal2D, "spacing = 0.02", "spacing = -0.02");
  EXPECT_CONTAINS(errorOf(sp),
                  at(sp, "spacing") + "11: error: key 'numerics.spacing': must be > 0, got -0.02");
  const std::string zero = replaced(kMinimal2D, "spacing = 0.02", "spacing = 0");
  EXPECT_CONTAINS(errorOf(zero), "key 'numerics.spacing': must be > 0, got 0");
  const std::string inf = replaced(kMinimal2D, "spacing = 0.02", "spacing = inf");
  EXPECT_CONTAINS(errorOf(inf), "key 'numerics.spacing': must be a finite number, got inf");
  const std::string nan = replaced(kMinimal2D, "[0.0, 0.0]", "[0.0, nan]");
  EXPECT_CONTAINS(errorOf(nan), "key 'fluid_block[0].min[1]': must be a finite number, got nan");
  const std::string gamma = replaced(kMinimal2D, "[fluid]", "[fluid]\ngamma = 1");
  EXPECT_CONTAINS(errorOf(gamma),
                  at(gamma, "gamma") + "9: error: key 'fluid.gamma': must be > 1, got 1");
  const std::string hf = replaced(kMinimal2D, "end_time = 1.0", "end_time = 1.0\nh_factor = 3.5");
  EXPECT_CONTAINS(errorOf(hf), "key 'numerics.h_factor': must be in [1, 3], got 3.5");
  const std::string visc = replaced(kMinimal2D, "[fluid]", "[fluid]\nviscosity = -1e-3");
  EXPECT_CONTAINS(errorOf(visc), "key 'fluid.viscosity': must be >= 0, got -0.001");
  const std::string dd =
      replaced(kMinimal2D, "end_time = 1.0", "end_time = 1.0\ndensity_diffusion = 1.5");
  EXPECT_CONTAINS(errorOf(dd), "key 'numerics.density_diffusion': must be in [0, 1], got 1.5");
  const std::string bv = replaced(kMinimal2D, "[fluid]", "[fluid]\nboundary_viscosity = -0.5");
  EXPECT_CONTAINS(errorOf(bv), "key 'fluid.boundary_viscosity': must be in [0, 1], got -0.5");
  const std::string sh =
      replaced(kMinimal2D, "end_time = 1.0", "end_time = 1.0\nshepard_every = -1");
  EXPECT_CONTAINS(errorOf(sh), "key 'numerics.shepard_every': must be >= 0, got -1");
  const std::string big =
      replaced(kMinimal2D, "end_time = 1.0", "end_time = 1.0\nshepard_every = 3000000000");
  EXPECT_CONTAINS(errorOf(big),
                  "key 'numerics.shepard_every': must be in [0, 2147483647], got 3000000000");
  const std::string layers =
      appended(kMinimal2D, "[[wall]]\nshape = \"tank\"\nmin = [0, 0]\nmax = [2, 1]\nlayers = 11\n");
  EXPECT_CONTAINS(
      errorOf(layers),
      at(layers, "layers") + "10: error: key 'wall[0].layers': must be in [1, 10], got 11");
  const std::string kernel =
      replaced(kMinimal2D, "end_time = 1.0", "end_time = 1.0\nkernel = \"gauss\"");
  EXPECT_CONTAINS(errorOf(kernel), at(kernel, "kernel") +
                                       "10: error: key 'numerics.kernel': must be \"cubic_spline\" "
                                       "or \"wendland_c2\", got \"gauss\"");
  const std::string bnd =
      replaced(kMinimal2D, "end_time = 1.0", "end_time = 1.0\nboundary = \"ghost\"");
  EXPECT_CONTAINS(errorOf(bnd), at(bnd, "boundary") +
                                    "12: error: key 'numerics.boundary': must be \"dynamic\" "
                                    "or \"mdbc\", got \"ghost\"");
  // The mDBC study options are gone: a case file that still has one is told.
  const std::string slip = replaced(kMinimal2D, "end_time = 1.0",
                                    "end_time = 1.0\nboundary = \"mdbc\"\nmdbc_slip = \"mirror\"");
  EXPECT_CONTAINS(errorOf(slip), "unknown key 'numerics.mdbc_slip'");
  const std::string probe = appended(kMinimal2D, "[[probe]]\nname = \"a\"\ntype = \"speed\"\n");
  EXPECT_CONTAINS(errorOf(probe),
                  at(probe, "type = \"speed") +
                      "8: error: key 'probe[0].type': must be one of \"pressure\", "
                      "\"surface_height\", \"front\", \"velocity\", \"wall_pressure\", got "
                      "\"speed\"");
  const std::string vel = appended(kMinimal2D, "[[probe]]\nname = \"u\"\ntype = \"velocity\"\n");
  EXPECT_CONTAINS(errorOf(vel),
                  "missing key 'probe[0].position' (point where the velocity is sampled");
  const std::string name = replaced(kMinimal2D, "\"base\"", "\"dam break\"");
  EXPECT_CONTAINS(errorOf(name), at(name, "name") +
                                     "8: error: key 'case.name': must be letters, digits, '_' and "
                                     "'-' only ([A-Za-z0-9_-]+), got \"dam break\"");
  const std::string pname = appended(kMinimal2D, "[[probe]]\nname = \"a-b\"\ntype = \"front\"\n");
  EXPECT_CONTAINS(errorOf(pname), "key 'probe[0].name': must be letters, digits and '_' only");
  const std::string empty = replaced(kMinimal2D, "\"base\"", "\"\"");
  EXPECT_CONTAINS(errorOf(empty), "key 'case.name': must be letters");
}

TEST(CaseFile, MissingRequiredKey) {
  const std::string sp = replaced(kMinimal2D, "spacing = 0.02\n", "");
  EXPECT_CONTAINS(errorOf(sp), at(sp, "[numerics]") +
                                   "1: error: missing key 'numerics.spacing' (initial particle "
                                   "spacing dp [m])");
  const std::string end = replaced(kMinimal2D, "end_time = 1.0\n", "");
  EXPECT_CONTAINS(errorOf(end),
                  at(end, "[numerics]") + "1: error: missing key 'numerics.end_time'");
  // No enclosing table in the file: no position.
  const std::string num = replaced(kMinimal2D, "[numerics]\nspacing = 0.02\nend_time = 1.0\n", "");
  EXPECT_CONTAINS(errorOf(num), "t.toml: error: missing key 'numerics' (");
  const std::string cs = replaced(kMinimal2D, "[case]\nname = \"base\"\ndimension = 2\n", "");
  EXPECT_CONTAINS(errorOf(cs), "t.toml: error: missing key 'case' (");
  const std::string name = replaced(kMinimal2D, "name = \"base\"\n", "");
  EXPECT_CONTAINS(errorOf(name), "t.toml:1:1: error: missing key 'case.name' (");
  const std::string dim = replaced(kMinimal2D, "dimension = 2\n", "");
  EXPECT_CONTAINS(errorOf(dim), "t.toml:1:1: error: missing key 'case.dimension' (2 or 3)");
  const std::string block =
      replaced(kMinimal2D, "[[fluid_block]]\nmin = [0.0, 0.0]\nmax = [1.0, 0.5]\n", "");
  EXPECT_CONTAINS(errorOf(block), "t.toml: error: missing key 'fluid_block' (at least one");
  const std::string empty = "fluid_block = []\n" + block;
  EXPECT_CONTAINS(errorOf(empty), "key 'fluid_block': must not be empty");
  const std::string min = replaced(kMinimal2D, "min = [0.0, 0.0]\n", "");
  EXPECT_CONTAINS(errorOf(min), at(min, "[[fluid_block]]") +
                                    "1: error: missing key 'fluid_block[0].min' (lower corner");
  const std::string shape = appended(kMinimal2D,
                                     "[[wall]]\nshape = \"tank\"\nmin = [0, 0]\nmax = [2, 1]\n"
                                     "[[wall]]\nmin = [0, 0]\nmax = [2, 1]\n");
  EXPECT_CONTAINS(errorOf(shape),
                  "t.toml:19:1: error: missing key 'wall[1].shape' (\"tank\" or "
                  "\"block\")");
  const std::string domain = appended(kMinimal2D, "[domain]\nmin = [0, 0]\n");
  EXPECT_CONTAINS(errorOf(domain), at(domain, "[domain]") + "1: error: missing key 'domain.max' (");
  const std::string ptype = appended(kMinimal2D, "[[probe]]\nname = \"a\"\n");
  EXPECT_CONTAINS(errorOf(ptype), at(ptype, "[[probe]]") + "1: error: missing key 'probe[0].type'");
  const std::string pname = appended(kMinimal2D, "[[probe]]\ntype = \"front\"\n");
  EXPECT_CONTAINS(errorOf(pname), at(pname, "[[probe]]") + "1: error: missing key 'probe[0].name'");
  const std::string ppos = appended(kMinimal2D, "[[probe]]\nname = \"a\"\ntype = \"pressure\"\n");
  EXPECT_CONTAINS(errorOf(ppos),
                  at(ppos, "[[probe]]") + "1: error: missing key 'probe[0].position'");
  const std::string speed =
      appended(kMinimal2D, "[[gate]]\nmin = [0, 0]\nmax = [2, 1]\nmotion = \"lift\"\n");
  EXPECT_CONTAINS(errorOf(speed),
                  at(speed, "[[gate]]") + "1: error: missing key 'gate[0].speed' (");
}

TEST(CaseFile, MissingSoundSpeed) {
  const std::string text = replaced(kMinimal2D, "sound_speed = 20.0", "density = 1000");
  EXPECT_CONTAINS(errorOf(text), at(text, "[fluid]") +
                                     "1: error: missing key 'fluid.sound_speed' (or bulk_modulus "
                                     "or max_velocity: fixes c0 of the Murnaghan EOS)");
  const std::string none = replaced(kMinimal2D, "[fluid]\nsound_speed = 20.0\n", "");
  EXPECT_CONTAINS(errorOf(none), "t.toml: error: missing key 'fluid.sound_speed' (or bulk_modulus");
}

TEST(CaseFile, TwoSoundSpeedKeys) {
  const std::string text =
      replaced(kMinimal2D, "sound_speed = 20.0", "sound_speed = 20.0\nbulk_modulus = 5e4");
  EXPECT_CONTAINS(errorOf(text), at(text, "bulk_modulus") +
                                     "1: error: key 'fluid.bulk_modulus': only one of sound_speed, "
                                     "bulk_modulus and max_velocity may be given, but "
                                     "'fluid.sound_speed' is given too (line 6)");
  // The later one in the file is the offending one, whatever toml++'s key order.
  const std::string rev =
      replaced(kMinimal2D, "sound_speed = 20.0", "max_velocity = 2\nbulk_modulus = 5e4");
  EXPECT_CONTAINS(errorOf(rev), at(rev, "bulk_modulus") + "1: error: key 'fluid.bulk_modulus'");
}

TEST(CaseFile, BoxMinNotBelowMax) {
  const std::string text = replaced(kMinimal2D, "max = [1.0, 0.5]", "max = [1.0, 0.0]");
  EXPECT_CONTAINS(errorOf(text), at(text, "max = [") +
                                     "7: error: key 'fluid_block[0].max': must be greater than "
                                     "min in every component, got max[1] = 0 <= min[1] = 0");
  const std::string dom = appended(kMinimal2D, "[domain]\nmin = [0, 0]\nmax = [-1, 1]\n");
  EXPECT_CONTAINS(errorOf(dom),
                  at(dom, "max = [-1") + "7: error: key 'domain.max': must be greater");
}

TEST(CaseFile, WrongArrayLength) {
  const std::string g = appended(kMinimal2D, "[physics]\ngravity = [0, 0, -9.81]\n");
  EXPECT_CONTAINS(errorOf(g), at(g, "gravity") +
                                  "11: error: key 'physics.gravity': must have 2 numbers (one per "
                                  "dimension; dimension = 2), got 3");
  const std::string box = replaced(kMinimal2D, "min = [0.0, 0.0]", "min = [0.0]");
  EXPECT_CONTAINS(errorOf(box),
                  at(box, "min = [") + "7: error: key 'fluid_block[0].min': must have 2");
  const std::string p3d = replaced(
      replaced(replaced(kMinimal2D, "dimension = 2", "dimension = 3"), "[0.0, 0.0]", "[0, 0, 0]"),
      "[1.0, 0.5]", "[1, 1, 1]");
  const std::string sh =
      appended(p3d, "[[probe]]\nname = \"h\"\ntype = \"surface_height\"\nposition = [1, 2, 3]\n");
  EXPECT_CONTAINS(errorOf(sh), at(sh, "position") +
                                   "12: error: key 'probe[0].position': must have 2 numbers (the "
                                   "horizontal position; dimension - 1 = 2), got 3");
  const std::string pr =
      appended(p3d, "[[probe]]\nname = \"p\"\ntype = \"pressure\"\nposition = [1, 2]\n");
  EXPECT_CONTAINS(errorOf(pr),
                  "key 'probe[0].position': must have 3 numbers (one per dimension; "
                  "dimension = 3), got 2");
}

TEST(CaseFile, DuplicateProbeNames) {
  const std::string text =
      appended(kMinimal2D,
               "[[probe]]\nname = \"front\"\ntype = \"front\"\n"
               "[[probe]]\nname = \"p\"\ntype = \"pressure\"\nposition = [1, 0]\n"
               "[[probe]]\nname = \"front\" # again\ntype = \"front\"\n");
  EXPECT_CONTAINS(errorOf(text), at(text, "name = \"front\" # again") +
                                     "8: error: key 'probe[2].name': duplicate probe name "
                                     "\"front\" (already used by 'probe[0].name' on line 16)");
}

TEST(CaseFile, OpenTopOnBlock) {
  const std::string text = appended(
      kMinimal2D, "[[wall]]\nshape = \"block\"\nmin = [0, 0]\nmax = [2, 1]\nopen_top = false\n");
  EXPECT_CONTAINS(errorOf(text), at(text, "open_top") +
                                     "1: error: key 'wall[0].open_top': only allowed when shape = "
                                     "\"tank\", not with shape = \"block\"");
}

TEST(CaseFile, SpeedOnRemoveGate) {
  const std::string text =
      appended(kMinimal2D, "[[gate]]\nmin = [0, 0]\nmax = [2, 1]\nspeed = 1.0\n");
  EXPECT_CONTAINS(errorOf(text), at(text, "speed = 1.0") +
                                     "1: error: key 'gate[0].speed': only allowed when motion = "
                                     "\"lift\", not with motion = \"remove\"");
  const std::string bad =
      appended(kMinimal2D, "[[gate]]\nmin = [0, 0]\nmax = [2, 1]\nmotion = \"lift\"\nspeed = 0\n");
  EXPECT_CONTAINS(errorOf(bad), "key 'gate[0].speed': must be > 0, got 0");
  const std::string late =
      appended(kMinimal2D, "[[gate]]\nmin = [0, 0]\nmax = [2, 1]\nstart_time = 0.5\n");
  EXPECT_CONTAINS(errorOf(late), "key 'gate[0].start_time': only allowed when motion = \"lift\"");
}

TEST(CaseFile, ProbeKeysDependOnType) {
  const std::string pos =
      appended(kMinimal2D, "[[probe]]\nname = \"f\"\ntype = \"front\"\nposition = [1, 0]\n");
  EXPECT_CONTAINS(errorOf(pos), at(pos, "position") +
                                    "1: error: key 'probe[0].position': not allowed when type = "
                                    "\"front\"");
  const std::string mh = appended(
      kMinimal2D,
      "[[probe]]\nname = \"p\"\ntype = \"pressure\"\nposition = [1, 0]\nmin_height = 0.1\n");
  EXPECT_CONTAINS(errorOf(mh), at(mh, "min_height") +
                                   "1: error: key 'probe[0].min_height': only allowed when type = "
                                   "\"front\", not with type = \"pressure\"");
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
  const auto c = sphfsi::app::parseFullCase(text, "t.toml");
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
      sphfsi::app::parseFullCase(appended(kMinimal2D, body), "t.toml");
    } catch (const sphfsi::app::CaseError& e) {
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
  EXPECT_NO_THROW(sphfsi::app::parseCase(ok, kFile));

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

}  // namespace
