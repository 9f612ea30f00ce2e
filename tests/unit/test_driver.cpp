// fsi::Driver, the one run driver of the command, the API and the tests:
// open boundaries (outflow faces) against lost fluid, structures that
// would leave the domain, and the failures it turns into exit codes.
#include <gtest/gtest.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fsi/Case.hpp>
#include <fsi/Coupler.hpp>
#include <fsi/Driver.hpp>
#include <fsi/Validate.hpp>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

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

/// Runs `run` to its end; the code and message of the RunFailure that
/// stopped it ({0, ""} when none did).
std::pair<int, std::string> failureOf(fsi::Driver& run) {
  run.start();
  try {
    while (!run.finished()) run.step();
  } catch (const fsi::RunFailure& e) {
    return {e.code(), e.what()};
  }
  return {0, ""};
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
  const auto [code, m] = failureOf(run);
  EXPECT_EQ(code, fsi::kLostExit) << m;
  EXPECT_NE(m.find("have left the domain at step"), std::string::npos) << m;
  EXPECT_NE(m.find("(xmax "), std::string::npos) << m;
  EXPECT_NE(m.find("through the domain's xmax face"), std::string::npos) << m;
  EXPECT_NE(m.find("name that face in [domain] outflow"), std::string::npos) << m;
  EXPECT_NE(m.find("the last good state"), std::string::npos) << m;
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
  const auto [code, m] = failureOf(run);
  EXPECT_EQ(code, fsi::kLostExit) << m;
  EXPECT_NE(m.find("an interface particle of 'carried'"), std::string::npos) << m;
  EXPECT_NE(m.find("xmax face"), std::string::npos) << m;
  EXPECT_NE(m.find("enlarge it"), std::string::npos) << m;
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

/// A fixed box in a tank of still water, its particles in `layers` layers.
std::string boxInWater(int layers) {
  return R"([case]
name = "box"
dimension = 2
[fluid]
max_velocity = 2.0
[numerics]
spacing = 0.01
end_time = 0.01
[[fluid_block]]
min = [0.0, 0.0]
max = [0.3, 0.2]
[[wall]]
shape = "tank"
min = [0.0, 0.0]
max = [0.3, 0.3]
[[body]]
name = "box"
shape = "box"
min = [0.1, 0.05]
max = [0.2, 0.1]
density = 500.0
fixed = ["x", "y", "rz"]
layers = )" +
         std::to_string(layers) + "\n";
}

/// The message of the fsi::Error (kind Input) resuming `bag` into a coupler
/// of case `c` throws; "" when it does not throw.
std::string resumeError(const fsi::Case& c, const fsi::StateBag& bag) {
  fsi::Coupler<2> into(c.fluid, c.bodies, c.solids);
  try {
    into.resume(bag);
  } catch (const fsi::Error& e) {
    EXPECT_EQ(e.kind(), fsi::Error::Kind::Input) << e.what();
    return e.what();
  }
  return "";
}

// A checkpoint is not trusted: the structure particles' structure and point
// are checked before anything indexes by them (a corrupt file, or a restart
// with a changed case), and so is the fluid's state (libsph's own checks).
TEST(Driver, ResumeChecksTheCheckpointBeforeIndexingByIt) {
  const fsi::Case c = fsi::parseFullCase(boxInWater(3), "box.toml");
  fsi::StateBag bag;
  {
    fsi::Coupler<2> from(c.fluid, c.bodies, c.solids);
    from.step();
    from.checkpoint(bag);
  }
  bag.source = "ck.h5";
  EXPECT_EQ(resumeError(c, bag), "");  // the checkpoint itself resumes
  const auto& kind = bag.ints.at("fluid/kind");
  const std::size_t s =
      static_cast<std::size_t>(std::find(kind.begin(), kind.end(), 2) - kind.begin());
  ASSERT_LT(s, kind.size());
  {
    fsi::StateBag bad = bag;  // a structure particle of a structure the case lacks
    bad.ints["fluid/group"][s] = 7;
    EXPECT_NE(resumeError(c, bad).find("ck.h5: a structure particle of structure 7"),
              std::string::npos);
  }
  {
    fsi::StateBag bad = bag;  // an id beyond the case's particles
    bad.ints["fluid/id"][s] = 1 << 30;
    EXPECT_NE(resumeError(c, bad).find("not one of its"), std::string::npos);
  }
  {
    fsi::StateBag bad = bag;  // a kind no particle has
    bad.ints["fluid/kind"][0] = 9;
    EXPECT_NE(resumeError(c, bad).find("has kind 9"), std::string::npos);
  }
  {
    fsi::StateBag bad = bag;  // a field cut short
    bad.reals["fluid/rho"].pop_back();
    EXPECT_NE(resumeError(c, bad).find("ck.h5"), std::string::npos);
  }
  // restart --case with the body's layers changed: its particles are
  // others (fewer), and the checkpoint's are not its points.
  const fsi::Case thinner = fsi::parseFullCase(boxInWater(2), "box.toml");
  EXPECT_NE(resumeError(thinner, bag).find("a changed layers, spacing or mesh?"),
            std::string::npos);
}

// The whole case's checks are the library's (fsi::validate): the case
// reader reports them at the key's line, and a case made of parameter
// structs (the coupler API's) gets the same error from the driver.
TEST(Driver, ACaseOfParameterStructsGetsTheReadersErrors) {
  const std::string sunk = boxInWater(3);
  // The box's bottom 2 cm below the tank's floor: into the floor's layers.
  std::string text = sunk;
  text.replace(text.find("min = [0.1, 0.05]"), 17, "min = [0.1, -0.02]");
  try {
    (void)fsi::parseFullCase(text, "sunk.toml");
    FAIL() << "a body sunk into the floor passed";
  } catch (const fsi::CaseError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("sunk.toml:19:1: error: key 'body[0].min': the body 'box'"), std::string::npos)
        << m;
    EXPECT_NE(m.find("into wall[0]"), std::string::npos) << m;
  }
  fsi::Case c = fsi::parseFullCase(sunk, "box.toml");
  c.bodies[0].box.min[1] = -0.02;  // the same, made by hand
  EXPECT_THROW(fsi::validate(c), fsi::CaseError);
  try {
    fsi::Driver run(c, fsi::RunOptions{});
    FAIL() << "the driver took a body sunk into the floor";
  } catch (const fsi::CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'body[0].min': the body 'box'"), std::string::npos)
        << e.what();
  }
  // A structure's range, from the library's table (fsi::paramRanges()).
  c = fsi::parseFullCase(sunk, "box.toml");
  c.bodies[0].layers = 0;
  try {
    (void)fsi::validate(c);
    FAIL() << "layers = 0 passed";
  } catch (const fsi::CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'body[0].layers': must be in [1, 10], got 0"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(fsi::paramRange("body.layers").lo, 1.0);
}

// The recommended setup is the library's default (every shipped validation
// case runs it), and the seed paper's one switch away: a case file's
// [numerics] setup = "paper", or sph::applySetup().
TEST(Driver, TheRecommendedSetupIsTheDefault) {
  const sph::CaseParams p;
  EXPECT_EQ(p.fluid.q1, 0.1);
  EXPECT_EQ(p.fluid.q2, 0.02);
  EXPECT_EQ(p.numerics.density_diffusion, 0.1);
  EXPECT_EQ(p.numerics.shepard_every, 30);
  EXPECT_EQ(p.numerics.h_factor, 1.3);
  EXPECT_EQ(p.numerics.boundary, sph::BoundaryType::Dynamic);
  EXPECT_EQ(p.numerics.kernel, sph::KernelType::CubicSpline);
  const std::string bare = fallingBlock("");
  const fsi::Case recommended = fsi::parseFullCase(bare, "bare.toml");
  EXPECT_EQ(recommended.fluid.fluid.q2, 0.02);
  EXPECT_EQ(recommended.fluid.numerics.density_diffusion, 0.1);
  std::string text = bare;
  text.replace(text.find("[numerics]\n"), 10, "[numerics]\nsetup = \"paper\"\n");
  const fsi::Case paper = fsi::parseFullCase(text, "paper.toml");
  EXPECT_EQ(paper.fluid.fluid.q2, 1e-12);
  EXPECT_EQ(paper.fluid.numerics.density_diffusion, 0.0);
  sph::CaseParams q;
  sph::applySetup(q, sph::Setup::Paper);
  EXPECT_EQ(q.fluid.q2, 1e-12);
  EXPECT_EQ(q.numerics.density_diffusion, 0.0);
  // A key given explicitly overrides the preset.
  text.replace(text.find("setup = \"paper\"\n"), 16,
               "setup = \"paper\"\ndensity_diffusion = 0.05\n");
  EXPECT_EQ(fsi::parseFullCase(text, "paper.toml").fluid.numerics.density_diffusion, 0.05);
}

}  // namespace

namespace {

/// A 2D dam break in a tank whose water hits the far wall within the run:
/// a wall-pressure sensor on that wall near the bed (its reading jumps at
/// the impact) and a pressure probe in the reservoir.
std::string sensorCase(double probeInterval, double cutoff) {
  std::string text = R"([case]
name = "sensors"
dimension = 2
[fluid]
max_velocity = 3.0
[numerics]
spacing = 0.01
end_time = 0.25
[[fluid_block]]
min = [0.0, 0.0]
max = [0.1, 0.2]
[[wall]]
shape = "tank"
min = [0.0, 0.0]
max = [0.3, 0.3]
[[probe]]
name = "wall"
type = "wall_pressure"
position = [0.3, 0.02]
radius = 0.02
)";
  if (cutoff > 0.0) text += "filter_cutoff = " + std::to_string(cutoff) + "\n";
  text += R"([[probe]]
name = "reservoir"
type = "pressure"
position = [0.05, 0.05]
[[probe]]
name = "level"
type = "surface_height"
position = [0.05]
[output]
probe_interval = )" +
          std::to_string(probeInterval) + "\n";
  return text;
}

struct Table {
  std::vector<std::string> head;
  std::vector<std::vector<double>> rows;
  std::size_t col(const std::string& name) const {
    const auto it = std::find(head.begin(), head.end(), name);
    EXPECT_NE(it, head.end()) << name;
    return static_cast<std::size_t>(it - head.begin());
  }
};

Table readCsv(const fs::path& path) {
  Table t;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::stringstream h(line);
  for (std::string c; std::getline(h, c, ',');) t.head.push_back(c);
  while (std::getline(in, line)) {
    std::stringstream r(line);
    std::vector<double> row;
    for (std::string c; std::getline(r, c, ',');) row.push_back(std::stod(c));
    t.rows.push_back(std::move(row));
  }
  return t;
}

/// The runs of the sensor and wall-load tests take one thread: the unit
/// tests run two at a time (ctest -j2), and two OpenMP runs on two cores
/// slow each other many times over.
struct OneThread {
  int saved = omp_get_max_threads();
  OneThread() { omp_set_num_threads(1); }
  ~OneThread() { omp_set_num_threads(saved); }
  OneThread(const OneThread&) = delete;
  OneThread& operator=(const OneThread&) = delete;
};

Table runSensors(double probeInterval, double cutoff, const std::string& tag) {
  const fsi::Case c = fsi::parseFullCase(sensorCase(probeInterval, cutoff), "sensors.toml");
  const fs::path out = scratch("sensors_" + tag);
  fsi::RunOptions o;
  o.output = out;
  const OneThread one;
  fsi::Driver run(c, o);
  run.run();
  Table t = readCsv(out / "sensors.csv");
  // t and the two sensors' mean and max (the surface gauge is no sensor).
  EXPECT_EQ(t.head, (std::vector<std::string>{"t", "wall_mean", "wall_max", "reservoir_mean",
                                              "reservoir_max"}));
  if (probeInterval == 0.0) {  // every step: the probes' samples, the steps' readings
    const Table p = readCsv(out / "probes.csv");
    t.rows.insert(t.rows.end(), p.rows.begin(), p.rows.end());  // (kept apart below)
    t.head.push_back(std::to_string(p.rows.size()));
  }
  fs::remove_all(out);
  return t;
}

// The sensors of sensors.csv are each step's reading, averaged and
// maximised over the output interval. A run writing every step gives the
// readings (probes.csv holds the same samples, the step's own); a run
// writing every 10 ms, the same steps (the interval changes no step), must
// give as each row's mean the time average of the readings over its
// interval and as its max their largest, and stamp the row at the
// interval's middle. The wall's reading jumps at the impact (t ~ 0.1 s),
// where a sample every 10 ms misses its peak and the max does not. With a
// 50 Hz filter the peak is lower.
TEST(Sensors, IntervalMeanAndMaxAreOfEveryStepsReading) {
  const Table every = runSensors(0.0, 0.0, "every");
  const std::size_t nProbe = std::stoul(every.head.back());
  const std::size_t nSensor = every.rows.size() - nProbe;
  ASSERT_EQ(nSensor, nProbe);
  ASSERT_GT(nProbe, 500u);
  // probes.csv: t, wall, reservoir, level; sensors.csv: t, wall_mean, wall_max, reservoir_*.
  std::vector<double> t, dt, wall, res;
  for (std::size_t n = 0; n < nProbe; ++n) {
    const auto& s = every.rows[n];
    const auto& p = every.rows[nSensor + n];
    t.push_back(p[0]);
    dt.push_back(n == 0 ? 0.0 : p[0] - t[n - 1]);
    wall.push_back(p[1]);
    res.push_back(p[2]);
    // Each row is its step's reading, stamped at the step's middle (the
    // mean to rounding, y dt / dt, printed to 9 digits).
    EXPECT_NEAR(s[1], p[1], 1e-8 * std::abs(p[1])) << "t = " << p[0];
    EXPECT_EQ(s[2], p[1]);
    EXPECT_NEAR(s[3], p[2], 1e-8 * std::abs(p[2]));
    EXPECT_EQ(s[4], p[2]);
    EXPECT_NEAR(s[0], p[0] - 0.5 * dt[n], 1e-9);  // (t printed to 9 digits)
  }

  const Table coarse = runSensors(0.01, 0.0, "coarse");
  const std::size_t mean = coarse.col("wall_mean"), max = coarse.col("wall_max");
  ASSERT_GE(coarse.rows.size(), 25u);
  std::size_t n = 1;
  double peakMax = 0.0, peakSample = 0.0;
  for (std::size_t r = 1; r < coarse.rows.size(); ++r) {
    double sum = 0.0, span = 0.0, hi = -1e300, sumR = 0.0, lo = 1e300;
    const double t0 = t[n - 1];
    // The steps of this interval: up to the first at or past its end.
    for (; n < t.size(); ++n) {
      sum += wall[n] * dt[n];
      sumR += res[n] * dt[n];
      span += dt[n];
      hi = std::max(hi, wall[n]);
      lo = std::min(lo, wall[n]);
      if (t[n] >= 0.01 * static_cast<double>(r) - 1e-12) break;
    }
    ++n;
    const auto& row = coarse.rows[r];
    // The readings were printed to 9 digits and the steps' lengths come
    // from times printed to 9 digits (1e-10 s on steps of ~1e-4 s): the
    // averages agree to 1e-5 of the interval's spread plus 1e-7 of its size.
    EXPECT_NEAR(row[mean], sum / span, 1e-5 * (hi - lo) + 1e-7 * std::abs(hi)) << "row " << r;
    EXPECT_NEAR(row[coarse.col("reservoir_mean")], sumR / span, 1e-3) << "row " << r;
    EXPECT_EQ(row[max], hi) << "row " << r;
    EXPECT_NEAR(row[0], t0 + 0.5 * span, 1e-9);
    peakMax = std::max(peakMax, row[max]);
    peakSample = std::max(peakSample, wall[n - 1]);  // what a sample at the row's time reads
  }
  // The impact's peak: the interval maxima hold it, the samples every 10 ms
  // need not (no bound on how much they miss; the max is at least theirs).
  EXPECT_GE(peakMax, peakSample);
  EXPECT_GT(peakMax, 2000.0);  // an impact well above the 0.02 m hydrostatic head's ~200 Pa

  // Filtered at 50 Hz the readings' peak is lower (a low-pass cannot
  // overshoot a signal that starts at rest), and the interval means of a
  // slow reading (the reservoir) hardly move.
  const Table filtered = runSensors(0.01, 50.0, "filtered");
  double peakFiltered = 0.0;
  for (const auto& row : filtered.rows) peakFiltered = std::max(peakFiltered, row[max]);
  std::printf(
      "sensors: %zu steps, %zu rows; wall peak: interval max %.0f Pa, sampled %.0f Pa, "
      "50 Hz filtered %.0f Pa\n",
      nProbe, coarse.rows.size(), peakMax, peakSample, peakFiltered);
  EXPECT_LT(peakFiltered, peakMax);
  EXPECT_GT(peakFiltered, 0.0);
}

// A filter on a probe that is not a sensor is an error naming the key.
TEST(Sensors, AFilterOnAProbeThatIsNoSensorIsAnError) {
  std::string text = sensorCase(0.01, 0.0);
  text +=
      "[[probe]]\nname = \"gauge\"\ntype = \"surface_height\"\nposition = [0.2]\n"
      "filter_cutoff = 10.0\n";
  try {
    fsi::parseFullCase(text, "sensors.toml");
    FAIL() << "accepted";
  } catch (const std::exception& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("filter_cutoff"), std::string::npos) << m;
    EXPECT_NE(m.find("sensors.toml"), std::string::npos) << m;
    EXPECT_NE(m.find("surface_height"), std::string::npos) << m;
  }
}

}  // namespace

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string withReplaced(std::string text, const std::string& from, const std::string& to) {
  const auto k = text.find(from);
  EXPECT_NE(k, std::string::npos) << from;
  if (k != std::string::npos) text.replace(k, from.size(), to);
  return text;
}

// A named wall's loads are the fluid's: in a settled tank the walls carry
// the water's weight, m g downward, and no net sideways force. Averaged
// over the last 0.5 s of 2 s (the column's remaining acoustic oscillation
// is ~1 % of the bed pressure).
TEST(WallLoads, ASettledTankCarriesTheWatersWeight) {
  const std::string text = withReplaced(
      withReplaced(slurp(fs::path(SPHFSI_SOURCE_DIR) / "data/cases/hydrostatic2d.toml"),
                   "shape = \"tank\"", "shape = \"tank\"\nname = \"tank\""),
      "spacing = 0.005", "spacing = 0.01");
  const fsi::Case c = fsi::parseFullCase(text, "hydrostatic2d.toml");
  const fs::path out = scratch("wall_loads");
  fsi::RunOptions o;
  o.output = out;
  const OneThread one;
  fsi::Driver run(c, o);
  run.run();
  const Table L = readCsv(out / "loads" / "tank.csv");
  ASSERT_TRUE(fs::exists(out / "loads" / "tank.h5"));
  const double m = run.coupler<2>().fluid().diagnostics().fluid_mass, g = 9.81;
  double fx = 0.0, fy = 0.0, fyP = 0.0, mz = 0.0;
  int n = 0;
  for (const auto& row : L.rows)
    if (row[0] >= 1.5) {
      fx += row[L.col("Fx")], fy += row[L.col("Fy")], fyP += row[L.col("Fy_pressure")];
      mz += row[L.col("Mz")], ++n;
    }
  ASSERT_GT(n, 10);
  fx /= n, fy /= n, fyP /= n, mz /= n;
  std::printf("tank: Fx %.2f N/m, Fy %.2f N/m (pressure %.2f), weight m g = %.2f N/m, Mz %.3f\n",
              fx, fy, fyP, m * g, mz);
  // 3 %: the hydrostatic bounds (weak compressibility ~0.5 %, the start-up
  // sloshing's remainder); the water at rest exerts no shear, and the two
  // side walls' pushes cancel, to 1 % of the weight.
  EXPECT_NEAR(fy, -m * g, 0.03 * m * g);
  EXPECT_NEAR(fx, 0.0, 0.01 * m * g);
  EXPECT_NEAR(fy - fyP, 0.0, 0.01 * m * g);
  // The weight acts at the tank's centre line: no moment about its box's centre
  // (1 % of m g times the half width).
  EXPECT_NEAR(mz, 0.0, 0.01 * m * g * 0.2);
  fs::remove_all(out);
}

// Naming a wall adds its loads and changes nothing else: every other file
// of the run (probes, sensors, diagnostics, frames) is the same byte for
// byte.
TEST(WallLoads, NamingAWallChangesNothingElse) {
  const std::string plain = sensorCase(0.01, 0.0);
  const std::string named =
      withReplaced(plain, "shape = \"tank\"", "shape = \"tank\"\nname = \"w\"");
  std::vector<fs::path> dirs;
  const OneThread one;
  for (const std::string* text : {&plain, &named}) {
    const fsi::Case c = fsi::parseFullCase(*text, "sensors.toml");
    dirs.push_back(scratch(dirs.empty() ? "plain" : "named"));
    fsi::RunOptions o;
    o.output = dirs.back();
    fsi::Driver(c, o).run();
  }
  int compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(dirs[0])) {
    if (!e.is_regular_file() || e.path().parent_path().filename() == "checkpoints") continue;
    const fs::path rel = fs::relative(e.path(), dirs[0]);
    EXPECT_EQ(slurp(e.path()), slurp(dirs[1] / rel)) << rel;
    ++compared;
  }
  EXPECT_GE(compared, 5);
  EXPECT_TRUE(fs::exists(dirs[1] / "loads" / "w.csv"));
  // The wall was hit: its loads are not zero.
  const Table L = readCsv(dirs[1] / "loads" / "w.csv");
  double peak = 0.0;
  for (const auto& row : L.rows) peak = std::max(peak, std::abs(row[L.col("Fx")]));
  EXPECT_GT(peak, 1.0);
  for (const fs::path& d : dirs) fs::remove_all(d);
}

// Walls, bodies and solids share one namespace (loads/<name>.csv).
TEST(WallLoads, AWallAndABodyOfOneNameAreAnError) {
  std::string text =
      withReplaced(sensorCase(0.01, 0.0), "shape = \"tank\"", "shape = \"tank\"\nname = \"b\"");
  text +=
      "[[body]]\nname = \"b\"\nshape = \"box\"\nmin = [0.2, 0.0]\nmax = [0.25, 0.05]\n"
      "density = 500.0\n";
  try {
    fsi::parseFullCase(text, "sensors.toml");
    FAIL() << "accepted";
  } catch (const std::exception& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("body[0].name"), std::string::npos) << m;
    EXPECT_NE(m.find("share one namespace"), std::string::npos) << m;
  }
}

}  // namespace

namespace {

// The same in 3D: a tank 0.1 m square holding 0.1 m of water released at
// its hydrostatic density carries the water's weight, averaged over
// 0.2-0.4 s (3 %, as in 2D; the start-up is smaller here, the column
// starting in equilibrium), and no net sideways force or moment.
TEST(WallLoads, ASettledTankCarriesTheWatersWeightIn3D) {
  const std::string text = R"([case]
name = "tank3d"
dimension = 3
[fluid]
max_velocity = 1.5
[numerics]
spacing = 0.01
end_time = 0.4
[[fluid_block]]
min = [0.0, 0.0, 0.0]
max = [0.1, 0.1, 0.1]
[[wall]]
name = "tank"
shape = "tank"
min = [0.0, 0.0, 0.0]
max = [0.1, 0.1, 0.15]
[output]
probe_interval = 0.01
)";
  const fsi::Case c = fsi::parseFullCase(text, "tank3d.toml");
  const fs::path out = scratch("wall_loads_3d");
  fsi::RunOptions o;
  o.output = out;
  const OneThread one;
  fsi::Driver run(c, o);
  run.run();
  const Table L = readCsv(out / "loads" / "tank.csv");
  const double m = run.coupler<3>().fluid().diagnostics().fluid_mass, g = 9.81;
  double f[3] = {0, 0, 0}, mx = 0.0, my = 0.0;
  int n = 0;
  for (const auto& row : L.rows)
    if (row[0] >= 0.2) {
      f[0] += row[L.col("Fx")], f[1] += row[L.col("Fy")], f[2] += row[L.col("Fz")];
      mx += row[L.col("Mx")], my += row[L.col("My")], ++n;
    }
  ASSERT_GT(n, 10);
  for (double& v : f) v /= n;
  mx /= n, my /= n;
  std::printf("tank3d: F = (%.3f, %.3f, %.3f) N, weight m g = %.3f N, M = (%.4f, %.4f) N m\n", f[0],
              f[1], f[2], m * g, mx, my);
  EXPECT_NEAR(f[2], -m * g, 0.03 * m * g);
  EXPECT_NEAR(f[0], 0.0, 0.01 * m * g);
  EXPECT_NEAR(f[1], 0.0, 0.01 * m * g);
  // About the box's centre (0.05, 0.05, 0.075) the weight through the
  // centre line has no moment: 1 % of m g times the half width.
  EXPECT_NEAR(mx, 0.0, 0.01 * m * g * 0.05);
  EXPECT_NEAR(my, 0.0, 0.01 * m * g * 0.05);
  fs::remove_all(out);
}

}  // namespace
