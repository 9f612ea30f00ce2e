// fsi::Driver, the one run driver of the command, the API and the tests:
// open boundaries (outflow faces) against lost fluid, structures that
// would leave the domain, and the failures it turns into exit codes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fsi/Case.hpp>
#include <fsi/Coupler.hpp>
#include <fsi/Driver.hpp>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

/// A 2D block of water 0.1 m square falling sideways (gravity along +x)
/// out of a domain that ends 0.1 m beyond it, with no walls: all of it
/// leaves through the xmax face within 0.2 s.
std::string fallingBlock(const std::string& domainExtra) {
  return R"([case]
name = "sideways"
dimension = 2
[fluid]
max_velocity = 2.0
[numerics]
spacing = 0.01
end_time = 0.25
[physics]
gravity = [9.81, 0.0]
[[fluid_block]]
min = [0.0, 0.0]
max = [0.1, 0.1]
hydrostatic = false
[domain]
min = [-0.05, -0.05]
max = [0.2, 0.15]
)" + domainExtra +
         R"(
[output]
probe_interval = 0.01
)";
}

fs::path scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("sphfsi_driver_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  return p;
}

std::string lastLine(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

TEST(Driver, FluidThroughAnOutflowFaceIsNotLost) {
  const fsi::Case c = fsi::parseFullCase(fallingBlock("outflow = [\"xmax\"]"), "sideways.toml");
  const fs::path out = scratch("outflow");
  fsi::RunOptions o;
  o.output = out;
  fsi::Driver run(c, o);
  ASSERT_NO_THROW(run.run());
  const sph::Departures& dep = run.coupler<2>().fluid().departures();
  // All 100 particles left, through xmax, and none is lost.
  EXPECT_EQ(dep.outflow_fluid, 100u);
  EXPECT_EQ(dep.outflow_by_face[1], 100u);
  EXPECT_EQ(dep.lost_fluid, 0u);
  EXPECT_NEAR(dep.outflow_mass, 100 * 1000.0 * 0.01 * 0.01, 1e-9);
  // diagnostics.csv gains the outflow column, ending at all of them.
  std::ifstream in(out / "diagnostics.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.substr(header.rfind(',') + 1), "outflow_fluid");
  const std::string last = lastLine(out / "diagnostics.csv");
  EXPECT_EQ(last.substr(last.rfind(',') + 1), "100");
  fs::remove_all(out);
}

TEST(Driver, FluidLeavingElsewhereIsLostAndNamesTheFace) {
  // The same block without the outflow face: more than 1 % lost stops the
  // run (exit code 5), and the message says where the water left and how
  // to let it.
  const fsi::Case c = fsi::parseFullCase(fallingBlock(""), "sideways.toml");
  const fs::path out = scratch("lost");
  fsi::RunOptions o;
  o.output = out;
  fsi::Driver run(c, o);
  run.start();
  try {
    while (!run.finished()) run.step();
    FAIL() << "the run did not stop";
  } catch (const fsi::RunFailure& e) {
    EXPECT_EQ(e.code(), fsi::kLostExit);
    const std::string m = e.what();
    EXPECT_NE(m.find("have left the domain at step"), std::string::npos) << m;
    EXPECT_NE(m.find("(xmax "), std::string::npos) << m;
    EXPECT_NE(m.find("through the domain's xmax face"), std::string::npos) << m;
    EXPECT_NE(m.find("name that face in [domain] outflow"), std::string::npos) << m;
    EXPECT_NE(m.find("the last good state"), std::string::npos) << m;
  }
  EXPECT_EQ(run.coupler<2>().fluid().departures().outflow_fluid, 0u);
  fs::remove_all(out);
}

TEST(Driver, AStructureLeavingTheDomainStopsTheRun) {
  // A box carried out of the domain at 2 m/s (a prescribed motion): its
  // interface particles would be removed one by one, silently shrinking
  // its wetted surface. The run stops instead, naming the structure.
  const std::string text = fallingBlock("") + R"(
[[body]]
name = "carried"
shape = "box"
min = [0.12, 0.0]
max = [0.16, 0.04]
density = 1000.0
[[body.prescribed]]
dof = "x"
velocity = 2.0
[[body.prescribed]]
dof = "y"
[[body.prescribed]]
dof = "rz"
)";
  fsi::Case c = fsi::parseFullCase(text, "carried.toml");
  c.fluid.gravity = std::array<double, 3>{0.0, 0.0, 0.0};  // the water stays; the box leaves
  fsi::Driver run(c, fsi::RunOptions{});
  run.start();
  try {
    while (!run.finished()) run.step();
    FAIL() << "the run did not stop";
  } catch (const fsi::RunFailure& e) {
    EXPECT_EQ(e.code(), fsi::kLostExit);
    const std::string m = e.what();
    EXPECT_NE(m.find("an interface particle of 'carried'"), std::string::npos) << m;
    EXPECT_NE(m.find("xmax face"), std::string::npos) << m;
    EXPECT_NE(m.find("enlarge it"), std::string::npos) << m;
  }
  // It stopped as the first particle left (x = 0.2 m: within the 0.04 s
  // the box's near face takes to get there, plus a step).
  EXPECT_LT(run.time(), 0.04 / 2.0 + 0.01);
}

TEST(Driver, OutflowFacesAreCheckedWhereTheyAreGiven) {
  auto message = [](const std::string& extra) {
    try {
      (void)fsi::parseFullCase(fallingBlock(extra), "sideways.toml");
    } catch (const fsi::CaseError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string a = message("outflow = [\"zmax\"]");
  EXPECT_NE(a.find("sideways.toml:18:"), std::string::npos) << a;
  EXPECT_NE(a.find("\"zmax\" is not a face of the 2D domain"), std::string::npos) << a;
  const std::string b = message("outflow = [\"xmax\", \"xmax\"]");
  EXPECT_NE(b.find("\"xmax\" is given twice"), std::string::npos) << b;
}

}  // namespace
