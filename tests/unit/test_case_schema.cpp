// The case schema: the page docs/case-files.md is generated from it, its
// defaults are the library's, its ranges are the library's one table of
// them, and validate() checks every range of that table.
#include <gtest/gtest.h>

#include <algorithm>
#include <fsi/Case.hpp>
#include <fsi/CaseSchema.hpp>
#include <fstream>
#include <sph/Error.hpp>
#include <sph/Params.hpp>
#include <sstream>
#include <string>

namespace {

namespace schema = fsi::schema;

TEST(CaseSchema, CaseFilesPageIsGeneratedFromIt) {
  const std::string path = std::string(SPHFSI_SOURCE_DIR) + "/docs/case-files.md";
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  std::stringstream page;
  page << in.rdbuf();
  EXPECT_TRUE(page.str() == schema::markdown())
      << "docs/case-files.md differs from the schema: regenerate it with\n"
         "  build/apps/sphfsi-case-doc > docs/case-files.md";
}

TEST(CaseSchema, RangesAreTheLibrarys) {
  for (const sph::ParamRange& r : sph::paramRanges()) {
    const std::string key = r.key;
    const auto dot = key.find('.');
    const schema::Section* s = schema::section(key.substr(0, dot));
    ASSERT_NE(s, nullptr) << key;
    const schema::Key* k = schema::key(*s, key.substr(dot + 1));
    ASSERT_NE(k, nullptr) << key;
    EXPECT_EQ(k->range.lo, r.range.lo) << key;
    EXPECT_EQ(k->range.hi, r.range.hi) << key;
    EXPECT_EQ(k->range.lo_open, r.range.lo_open) << key;
    EXPECT_EQ(k->range.hi_open, r.range.hi_open) << key;
  }
  EXPECT_THROW(sph::paramRange("fluid.nonsense"), sph::Error);
}

/// A case that sets no optional key of any section it has.
constexpr const char* kBare = R"([case]
name = "bare"
dimension = 2
[fluid]
sound_speed = 20.0
[numerics]
spacing = 0.02
end_time = 1.0
[[fluid_block]]
min = [0.0, 0.0]
max = [0.5, 0.4]
[[wall]]
shape = "tank"
min = [0.0, 0.0]
max = [1.0, 0.6]
[[gate]]
min = [0.5, 0.0]
max = [0.52, 0.4]
motion = "lift"
speed = 1.0
[[probe]]
name = "front"
type = "front"
[[probe]]
name = "wall"
type = "wall_pressure"
position = [1.0, 0.1]
[[body]]
name = "b"
shape = "box"
min = [0.7, 0.1]
max = [0.8, 0.2]
density = 500.0
[[body.spring]]
dof = "y"
stiffness = 10.0
[[body.prescribed]]
dof = "x"
[[solid]]
name = "s"
shape = "plate"
min = [0.6, 0.0]
max = [0.61, 0.05]
elements = [1, 4]
youngs_modulus = 1.0e6
poisson_ratio = 0.3
density = 1000.0
wetted = ["xmin"]
[[solid.prescribed]]
group = "ymin"
displacement = [0.0, 0.0]
)";

TEST(CaseSchema, DefaultsAreTheLibrarys) {
  const fsi::Case c = fsi::parseFullCase(kBare, "bare.toml");
  const sph::CaseParams& p = c.fluid;
  const sph::FluidParams f;
  const sph::NumericsParams n;
  EXPECT_EQ(p.fluid.rho0, f.rho0);
  EXPECT_EQ(p.fluid.gamma, f.gamma);
  EXPECT_EQ(p.fluid.viscosity, f.viscosity);
  EXPECT_EQ(p.fluid.q1, f.q1);
  EXPECT_EQ(p.fluid.q2, f.q2);
  EXPECT_EQ(p.fluid.boundary_viscosity, f.boundary_viscosity);
  EXPECT_EQ(p.numerics.kernel, n.kernel);
  EXPECT_EQ(p.numerics.h_factor, n.h_factor);
  EXPECT_EQ(p.numerics.cfl, n.cfl);
  EXPECT_EQ(p.numerics.max_dt, n.max_dt);
  EXPECT_EQ(p.numerics.shepard_every, n.shepard_every);
  EXPECT_EQ(p.numerics.density_diffusion, n.density_diffusion);
  EXPECT_EQ(p.numerics.boundary, n.boundary);
  const sph::FluidBlock fb;
  EXPECT_EQ(p.fluid_blocks.at(0).hydrostatic, fb.hydrostatic);
  const sph::WallSpec w;
  EXPECT_EQ(p.walls.at(0).layers, w.layers);
  EXPECT_EQ(p.walls.at(0).open_top, w.open_top);
  EXPECT_EQ(p.gates.at(0).start_time, sph::GateSpec{}.start_time);
  EXPECT_EQ(p.probes.at(0).min_height, sph::ProbeSpec{}.min_height);
  EXPECT_EQ(p.probes.at(1).radius, sph::ProbeSpec{}.radius);
  const sph::OutputParams o;
  EXPECT_EQ(p.output.frame_interval, o.frame_interval);
  EXPECT_EQ(p.output.probe_interval, o.probe_interval);
  const fsi::BodySpec b;
  const fsi::BodySpec& r = c.bodies.at(0);
  EXPECT_EQ(r.layers, b.layers);
  EXPECT_EQ(r.substeps, b.substeps);
  EXPECT_EQ(r.axis, b.axis);
  const fsi::Dof spring = r.dofs[1], law = r.dofs[0];
  EXPECT_EQ(spring.damping, fsi::Dof{}.damping);
  EXPECT_EQ(law.law.velocity, fsi::MotionLaw{}.velocity);
  EXPECT_EQ(law.law.amplitude, fsi::MotionLaw{}.amplitude);
  EXPECT_EQ(law.law.frequency, fsi::MotionLaw{}.frequency);
  EXPECT_EQ(law.law.phase, fsi::MotionLaw{}.phase);
  EXPECT_EQ(c.petsc_options, "");
  const fsi::SolidSpec sd;
  const fsi::SolidParams sp;
  const fsi::SolidSpec& sr = c.solids.at(0);
  EXPECT_EQ(sr.solid.mesh.type, fsi::ElementType::Quad9);  // order 2
  EXPECT_EQ(sr.solid.material.model, sp.material.model);
  EXPECT_EQ(sr.solid.rayleigh_mass, sp.rayleigh_mass);
  EXPECT_EQ(sr.solid.rayleigh_stiffness, sp.rayleigh_stiffness);
  EXPECT_EQ(sr.solid.spectral_radius, sp.spectral_radius);
  EXPECT_EQ(sr.layers, sd.layers);
  EXPECT_EQ(sr.coupling, sd.coupling);
  EXPECT_EQ(sr.coupling_tolerance, sd.coupling_tolerance);
  EXPECT_EQ(sr.coupling_iterations, sd.coupling_iterations);
  EXPECT_EQ(sr.advance_every, sd.advance_every);
  EXPECT_EQ(sr.solid.constraints.at(0).ramp_time, fsi::PrescribedDisplacement{}.ramp_time);
}

TEST(Params, ValidateChecksEveryRangeOfTheTable) {
  sph::CaseParams p = fsi::parseFullCase(kBare, "bare.toml").fluid;
  EXPECT_NO_THROW(sph::validate(p));
  // Every range of the table applies to this case (bar the two other ways
  // of fixing c0), so validate() checks each of them here.
  for (const sph::ParamRange& r : sph::paramRanges()) {
    const std::string key = r.key;
    if (key == "fluid.bulk_modulus" || key == "fluid.max_velocity") continue;
    // min_height: both probes (a front and a wall-pressure one) carry one.
    EXPECT_EQ(r.values(p).size(), key == "probe.min_height" ? 2u : 1u) << key;
  }
  auto message = [](const sph::CaseParams& q) -> std::string {
    try {
      sph::validate(q);
    } catch (const sph::Error& e) {
      return e.what();
    }
    return "";
  };
  sph::CaseParams q = p;
  q.fluid.q1 = -1.0;
  // The range, the value and the physical reason.
  EXPECT_EQ(message(q),
            "fluid.q1 must be >= 0, got -1: artificial viscosity dissipates; a negative Q1 would "
            "feed the flow energy");
  q = p;
  q.walls[0].layers = 11;
  EXPECT_EQ(message(q),
            "wall.layers must be in [1, 10], got 11: boundary particle layers: at least 1 (3 "
            "cover the kernel support 2h = 2.6 dp)");
  q = p;
  q.gates[0].speed = 0.0;
  EXPECT_EQ(message(q), "gate.speed must be > 0, got 0: a lifting gate moves");
  q = p;
  q.numerics.cfl = std::nan("");
  EXPECT_EQ(message(q),
            "numerics.cfl must be in (0, 1], got nan: the Courant number: above 1 the explicit "
            "step is unstable");
  // Every range has its reason.
  for (const sph::ParamRange& r : sph::paramRanges())
    EXPECT_GT(std::string(r.why).size(), 5u) << r.key;
}

std::string errorOf(const std::string& text) {
  try {
    fsi::parseFullCase(text, "bare.toml");
  } catch (const fsi::CaseError& e) {
    return e.what();
  }
  return "";
}

TEST(CaseFile, WallPressureProbes) {
  const std::string ok = std::string(kBare) +
                         "[[probe]]\nname = \"pw\"\ntype = \"wall_pressure\"\n"
                         "position = [1.0, 0.15]\nradius = 0.02\n";
  const sph::CaseParams p = fsi::parseFullCase(ok, "bare.toml").fluid;
  EXPECT_EQ(p.probes.back().type, sph::ProbeSpec::Type::WallPressure);
  EXPECT_EQ(p.probes.back().radius, 0.02);
  // Off every face by more than dp = 0.02: the line of its position.
  std::string off = ok;
  off.replace(off.find("position = [1.0, 0.15]"), 22, "position = [0.95, 0.15]");
  const auto line = 1 + std::count(off.begin(), off.begin() + off.find("position = [0.95"), '\n');
  EXPECT_NE(errorOf(off).find("bare.toml:" + std::to_string(line) + ":"), std::string::npos)
      << errorOf(off);
  EXPECT_NE(errorOf(off).find("key 'probe[2].position': the wall-pressure probe 'pw' is on no "
                              "wall face"),
            std::string::npos)
      << errorOf(off);
  // radius belongs to wall_pressure probes only.
  const std::string bad = std::string(kBare) +
                          "[[probe]]\nname = \"pp\"\ntype = \"pressure\"\n"
                          "position = [0.2, 0.1]\nradius = 0.02\n";
  EXPECT_NE(errorOf(bad).find("key 'probe[2].radius': only allowed when type = "
                              "\"wall_pressure\""),
            std::string::npos)
      << errorOf(bad);
  std::string neg = ok;
  neg.replace(neg.find("radius = 0.02"), 13, "radius = -1.0");
  EXPECT_NE(errorOf(neg).find("key 'probe[2].radius': must be >= 0, got -1"), std::string::npos)
      << errorOf(neg);
}

}  // namespace
