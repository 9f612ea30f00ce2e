// The case-file reader's errors: the position, key and wording of every
// class of user error (syntax, unknown keys, types, ranges, missing keys,
// keys that exclude each other).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <string_view>

#include "CaseFileTestUtil.hpp"
#include "case/TomlReader.hpp"

namespace {

using namespace casetest;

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
                                     "output, probe, body, solid, load_mesh, run, petsc)");
  const std::string bare = "title = \"x\"\n" + std::string(kMinimal2D);
  EXPECT_CONTAINS(errorOf(bare), "t.toml:1:1: error: unknown key 'title' at top level");
}

TEST(CaseFile, UnknownNestedKey) {
  const std::string text = replaced(kMinimal2D, "end_time = 1.0", "end_time = 1.0\nspacng = 0.01");
  EXPECT_CONTAINS(
      errorOf(text),
      at(text, "spacng") +
          "1: error: unknown key 'numerics.spacng' in [numerics] (known: setup, spacing, "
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

// A misspelt key gets the nearest known key suggested: within a third of
// its length in edits (insertions, deletions, substitutions, swaps of
// neighbours; letter case ignored), else none.
TEST(CaseFile, UnknownKeySuggestsTheNearestKnownOne) {
  const std::string typo = replaced(kMinimal2D, "spacing", "spacng");
  EXPECT_CONTAINS(errorOf(typo), "boundary, end_time); did you mean 'spacing'?");
  EXPECT_CONTAINS(errorOf(replaced(kMinimal2D, "spacing", "spcaing")), "did you mean 'spacing'?");
  EXPECT_CONTAINS(errorOf(replaced(kMinimal2D, "spacing", "Spacing")), "did you mean 'spacing'?");
  EXPECT_CONTAINS(errorOf(replaced(kMinimal2D, "[numerics]", "[numerik]")),
                  "did you mean 'numerics'?");
  const std::string far = replaced(kMinimal2D, "spacing = 0.02", "zz = 1\nspacing = 0.02");
  EXPECT_EQ(errorOf(far).find("did you mean"), std::string::npos) << errorOf(far);
  EXPECT_EQ(fsi::nearestName("layrs", {"shape", "min", "max", "layers", "open_top"}), "layers");
  EXPECT_EQ(fsi::nearestName("mx", {"min", "max"}), "max");
  EXPECT_EQ(fsi::nearestName("ma", {"mb", "mc"}), "mb");  // a tie: the first
  EXPECT_EQ(fsi::nearestName("title", {"case", "fluid", "numerics"}), "");
}

TEST(CaseFile, UnknownKeyInArrayEntry) {
  const std::string text =
      appended(kMinimal2D,
               "[[wall]]\nshape = \"tank\"\nmin = [0, 0]\nmax = [2, 1]\n"
               "[[wall]]\nshape = \"block\"\nmin = [0, 0]\nmax = [2, 1]\n"
               "[[wall]]\nshape = \"block\"\nmin = [0, 0]\nmax = [2, 1]\nlayrs = 2\n");
  EXPECT_CONTAINS(errorOf(text), at(text, "layrs") +
                                     "1: error: unknown key 'wall[2].layrs' in [[wall]] (known: "
                                     "name, shape, min, max, layers, open_top)");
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
                                    "12: error: key 'numerics.boundary': must be one of "
                                    "\"dynamic\", \"mdbc\", \"generalized\", got \"ghost\"");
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

// Integer keys whose range has no upper bound ([run] checkpoint_steps >= 0,
// checkpoints_kept >= 1): every value was refused as "must be in [0,
// -9223372036854775808]" (the infinite bound converted to an integer, which
// is undefined behaviour; the case fuzz target's UBSan reported it).
TEST(CaseFile, IntegerKeysWithoutAnUpperBound) {
  const std::string ok =
      appended(kMinimal2D, "\n[run]\ncheckpoint_steps = 10\ncheckpoints_kept = 3\n");
  const fsi::Case c = fsi::parseFullCase(ok, kFile);
  EXPECT_EQ(c.run.checkpoint_steps, 10);
  EXPECT_EQ(c.run.checkpoints_kept, 3);
  const std::string big = appended(kMinimal2D, "\n[run]\ncheckpoint_steps = 9223372036854775807\n");
  EXPECT_EQ(fsi::parseFullCase(big, kFile).run.checkpoint_steps, INT64_MAX);
  const std::string kept = appended(kMinimal2D, "\n[run]\ncheckpoints_kept = 0\n");
  EXPECT_CONTAINS(errorOf(kept), at(kept, "checkpoints_kept") +
                                     "20: error: key 'run.checkpoints_kept': must be >= 1, got 0");
  // An int field takes no more than an int (2^32 was truncated to 0).
  const std::string wide = appended(kMinimal2D, "\n[run]\ncheckpoints_kept = 4294967296\n");
  EXPECT_CONTAINS(errorOf(wide),
                  "key 'run.checkpoints_kept': must be in [1, 2147483647], got 4294967296");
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

}  // namespace
