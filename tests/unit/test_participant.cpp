// The coupler API as an external code sees it (linked against the shared
// library, libsphfsi_fsi, so only its exported API is reachable): the
// state machine, the checks on buffers, values and meshes with their
// documented messages and C error codes, and the implicit windows.
#include <fsi/fsi.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fsi/Participant.hpp>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace {

const std::string kCase = std::string(SPHFSI_SOURCE_DIR) + "/examples/spring_plate.toml";
const std::vector<double> kCorners{0.15, 0.06, 0.25, 0.06, 0.25, 0.12, 0.15, 0.12};
const std::vector<std::int64_t> kSegments{0, 1, 1, 2, 2, 3, 3, 0};

/// The message and kind of the fsi::Error f throws ("" if none).
template <class F>
std::pair<std::string, fsi::Error::Kind> error(F&& f) {
  try {
    f();
  } catch (const fsi::Error& e) {
    return {e.what(), e.kind()};
  }
  return {"", fsi::Error::Kind::Run};
}

#define EXPECT_ERROR(call, kind, text)                           \
  do {                                                           \
    const auto e = error([&] { call; });                         \
    EXPECT_EQ(e.second, fsi::Error::Kind::kind) << e.first;      \
    EXPECT_NE(e.first.find(text), std::string::npos) << e.first; \
  } while (0)

TEST(Participant, CallsOutOfOrderNameTheCallToMakeFirst) {
  fsi::Participant p(kCase);
  std::vector<double> f(8);
  EXPECT_ERROR(p.readForces(f), Order, "readForces(): call setInterfaceMesh() first");
  EXPECT_ERROR(p.initialize(), Order, "initialize(): call setInterfaceMesh() first");
  p.setInterfaceMesh(kCorners, kSegments);
  EXPECT_ERROR(p.advance(1e-5), Order, "advance(): call initialize() first");
  EXPECT_ERROR(p.setInterfaceMesh(kCorners, kSegments), Order,
               "setInterfaceMesh(): too late: setInterfaceMesh() has been called already");
  p.initialize();
  EXPECT_ERROR(p.initialize(), Order, "too late: initialize() has been called already");
  p.finalize();
  EXPECT_ERROR(p.time(), Order, "time(): the participant is finalized");
}

TEST(Participant, BufferSizesAndValuesAreChecked) {
  fsi::Participant p(kCase);
  p.setInterfaceMesh(kCorners, kSegments);
  p.initialize();
  std::vector<double> seven(7), eight(8, 0.0);
  EXPECT_ERROR(p.writeDisplacements(seven), Size,
               "writeDisplacements(): the displacement buffer holds 7 numbers; it must hold 8 (4 "
               "nodes x 2 components)");
  EXPECT_ERROR(p.readForces(seven), Size, "the force buffer holds 7 numbers; it must hold 8");
  eight[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_ERROR(p.writeVelocities(eight), Value,
               "writeVelocities(): velocity of node 1 component y is nan (must be finite)");
  EXPECT_ERROR(p.advance(std::numeric_limits<double>::quiet_NaN()), Value, "must be positive");
  EXPECT_ERROR(p.advance(1.0), Input, "passes the case's end time");
  // Nothing bad was taken in: the run goes on.
  EXPECT_NO_THROW(p.advance(p.fluidTimeStepSize()));
}

TEST(Participant, MeshesWithUnknownNodesOrHolesAreRejected) {
  fsi::Participant p(kCase);
  EXPECT_ERROR(p.setInterfaceMesh(kCorners, std::vector<std::int64_t>{0, 1, 1, 2, 2, 9, 9, 0}),
               Input, "facet 2 names node 9, but the nodes are numbered 0 to 3");
  const std::vector<std::int64_t> ids{10, 20, 30, 40};
  EXPECT_ERROR(
      p.setInterfaceMesh(kCorners, std::vector<std::int64_t>{10, 20, 20, 30, 30, 50, 50, 10}, ids),
      Input, "facet 2 names node id 50, which is not among the 4 ids given");
  EXPECT_ERROR(p.setInterfaceMesh(kCorners, std::vector<std::int64_t>{0, 1, 1, 2, 2, 3}), Input,
               "not closed");
  std::vector<double> bad = kCorners;
  bad[4] = std::numeric_limits<double>::infinity();
  EXPECT_ERROR(p.setInterfaceMesh(bad, kSegments), Value, "coordinate x of node 2 is inf");
  // The caller's numbering works, and the participant is still usable.
  EXPECT_NO_THROW(
      p.setInterfaceMesh(kCorners, std::vector<std::int64_t>{10, 20, 20, 30, 30, 40, 40, 10}, ids));
  EXPECT_EQ(p.nodeCount(), 4u);
}

TEST(Participant, BadCaseFilesNameTheFile) {
  EXPECT_ERROR(fsi::Participant("/nonexistent/case.toml"), Input, "/nonexistent/case.toml");
}

TEST(CApi, ErrorCodesAndMessages) {
  fsi_participant* p = nullptr;
  EXPECT_EQ(fsi_create("/nonexistent/case.toml", &p), FSI_ERROR_INPUT);
  EXPECT_NE(std::string(fsi_last_error()).find("/nonexistent/case.toml"), std::string::npos);
  EXPECT_EQ(p, nullptr);
  EXPECT_EQ(fsi_initialize(nullptr), FSI_ERROR_ARGUMENT);
  ASSERT_EQ(fsi_create(kCase.c_str(), &p), FSI_OK) << fsi_last_error();
  double f[8];
  EXPECT_EQ(fsi_read_forces(p, f, 8), FSI_ERROR_ORDER);
  EXPECT_STREQ(fsi_last_error(), "readForces(): call setInterfaceMesh() first");
  const std::int64_t unknown[8] = {0, 1, 1, 2, 2, 9, 9, 0};
  EXPECT_EQ(fsi_set_interface_mesh(p, kCorners.data(), 4, unknown, 4, nullptr), FSI_ERROR_INPUT);
  EXPECT_NE(std::string(fsi_last_error()).find("names node 9"), std::string::npos);
  ASSERT_EQ(fsi_set_interface_mesh(p, kCorners.data(), 4, kSegments.data(), 4, nullptr), FSI_OK);
  ASSERT_EQ(fsi_initialize(p), FSI_OK);
  EXPECT_EQ(fsi_write_displacements(p, f, 7), FSI_ERROR_SIZE);
  EXPECT_NE(std::string(fsi_last_error()).find("must hold 8"), std::string::npos);
  double u[8] = {0, 0, 0, NAN, 0, 0, 0, 0};
  EXPECT_EQ(fsi_write_displacements(p, u, 8), FSI_ERROR_VALUE);
  EXPECT_NE(std::string(fsi_last_error()).find("node 1 component y is nan"), std::string::npos);
  EXPECT_EQ(fsi_read_forces(p, f, 8), FSI_OK);
  EXPECT_STREQ(fsi_last_error(), "");
  // A checkpoint through the C API: written, and read into another.
  const std::string ck = ::testing::TempDir() + "/sphfsi_capi_ckpt.h5";
  EXPECT_EQ(fsi_write_checkpoint(p, nullptr), FSI_ERROR_VALUE);
  ASSERT_EQ(fsi_advance(p, 1e-4), FSI_OK);
  ASSERT_EQ(fsi_write_checkpoint(p, ck.c_str()), FSI_OK) << fsi_last_error();
  fsi_participant* q = nullptr;
  ASSERT_EQ(fsi_create(kCase.c_str(), &q), FSI_OK);
  ASSERT_EQ(fsi_set_interface_mesh(q, kCorners.data(), 4, kSegments.data(), 4, nullptr), FSI_OK);
  ASSERT_EQ(fsi_initialize(q), FSI_OK);
  EXPECT_EQ(fsi_read_checkpoint(q, "/nonexistent.h5"), FSI_ERROR_INPUT);
  ASSERT_EQ(fsi_read_checkpoint(q, ck.c_str()), FSI_OK) << fsi_last_error();
  double tp = 0, tq = 1;
  fsi_time(p, &tp);
  fsi_time(q, &tq);
  EXPECT_EQ(tp, tq);
  fsi_destroy(q);
  EXPECT_EQ(fsi_finalize(p), FSI_OK);
  EXPECT_EQ(fsi_finalize(p), FSI_ERROR_ORDER);
  fsi_destroy(p);
}

// advance(dt) longer than the fluid's step: the fluid sub-cycles (its
// steps, at most its stable dt each, land on the window's end exactly),
// and the forces read are finite means (the mean itself is checked on
// ExternalStructure.SubcycledWindowMeansTheImpulse).
TEST(Participant, LongWindowsSubcycleTheFluid) {
  fsi::Participant p(kCase);
  p.setInterfaceMesh(kCorners, kSegments);
  p.initialize();
  const double t0 = p.time(), dt = 3.5 * p.fluidTimeStepSize();
  p.advance(dt);
  EXPECT_EQ(p.time(), t0 + dt);
  std::vector<double> f(8);
  p.readForces(f);
  double fy = 0.0;
  for (int i = 1; i < 8; i += 2) fy += f[i];
  // Still water on a plate 0.1 x 0.06 m at rest: the buoyancy, 58.9 N/m,
  // to within the start's pressure transient (the fluid released at
  // uniform density), here under 50 %.
  EXPECT_NEAR(fy, 58.86, 0.5 * 58.86);
}

// 3D: a box of 12 triangles (the caller's ids from 1), at rest in still
// water. Its particles are the lattice sites of the box (6^3 = 216, all
// within 3 layers of the surface); the forces on its nodes sum to the
// buoyancy, up, and their moment about the box's centre vanishes by
// symmetry.
TEST(Participant, ThreeDimensionalBox) {
  fsi::Participant p(std::string(SPHFSI_SOURCE_DIR) + "/tests/data/participant3d.toml");
  ASSERT_EQ(p.dimension(), 3);
  std::vector<double> x;
  std::vector<std::int64_t> ids;
  for (int k = 0; k < 8; ++k) {
    x.insert(x.end(),
             {0.07 + 0.06 * (k & 1), 0.07 + 0.06 * ((k >> 1) & 1), 0.05 + 0.06 * ((k >> 2) & 1)});
    ids.push_back(k + 1);
  }
  // Outward triangles of the box (corner k at bits x, y, z), ids 1..8.
  const std::vector<std::int64_t> tri{1, 3, 2, 2, 3, 4, 5, 6, 7, 6, 8, 7, 1, 2, 5, 2, 6, 5,
                                      3, 7, 4, 4, 7, 8, 1, 5, 3, 3, 5, 7, 2, 4, 6, 4, 8, 6};
  p.setInterfaceMesh(x, tri, ids);
  p.initialize();
  EXPECT_EQ(p.interfaceParticles(), 216u);
  std::vector<double> f(24);
  for (int n = 0; n < 20; ++n) p.advance(p.fluidTimeStepSize());
  p.readForces(f);
  double F[3] = {0, 0, 0}, M[3] = {0, 0, 0};
  for (int a = 0; a < 8; ++a) {
    const double r[3] = {x[3 * a] - 0.1, x[3 * a + 1] - 0.1, x[3 * a + 2] - 0.08};
    const double* fa = &f[3 * a];
    for (int d = 0; d < 3; ++d) F[d] += fa[d];
    M[0] += r[1] * fa[2] - r[2] * fa[1];
    M[1] += r[2] * fa[0] - r[0] * fa[2];
    M[2] += r[0] * fa[1] - r[1] * fa[0];
  }
  const double buoyancy = 1000.0 * 9.81 * 0.06 * 0.06 * 0.06;
  // The start's pressure transient (released at uniform density) swings
  // the load by tens of per cent in the first steps.
  EXPECT_NEAR(F[2], buoyancy, 0.5 * buoyancy);
  // Box, lattice and tank are symmetric about the box's vertical axis: the
  // lateral force and the moment are round-off and the asymmetry of the
  // summation order (measured 1e-7 N and 4e-9 N m), far below 1e-4 of the
  // buoyancy (and of its moment scale, times the box's size).
  EXPECT_LT(std::hypot(F[0], F[1]), 1e-4 * buoyancy);
  EXPECT_LT(std::hypot(M[0], M[1], M[2]), 1e-4 * buoyancy * 0.06);
}

void drive(fsi::Participant& p, int from, int to, double& y, double& vy,
           std::vector<double>& forces, double dt, int* maxIterations = nullptr);

/// The examples' spring plate for `windows` windows; its heave.
double springPlate(fsi::InterfaceOptions o, int windows, int* maxIterations) {
  fsi::Participant p(kCase, o);
  p.setInterfaceMesh(kCorners, kSegments);
  p.initialize();
  double y = 0.0, vy = 0.0;
  std::vector<double> forces;
  *maxIterations = 0;
  drive(p, 0, windows, y, vy, forces, p.fluidTimeStepSize(), maxIterations);
  return y;
}

// Implicit windows converge (the written displacements agree with those
// the fluid saw to the tolerance) in a few sub-iterations, by both
// schemes, to the same fixed point. (The explicit run is another time
// discretisation, the loads lagging a step: on this light plate its heave
// after 60 steps is some 10 % off the implicit one's, so it is not a
// reference here.)
TEST(Participant, ImplicitWindowsConverge) {
  int itExplicit = 0, itAitken = 0, itIqn = 0;
  fsi::InterfaceOptions o;
  const double yExplicit = springPlate(o, 60, &itExplicit);
  o.coupling = fsi::Coupling::Aitken;
  o.tolerance = 1e-6;
  const double yAitken = springPlate(o, 60, &itAitken);
  o.coupling = fsi::Coupling::IqnIls;
  const double yIqn = springPlate(o, 60, &itIqn);
  EXPECT_EQ(itExplicit, 1);
  EXPECT_GT(itAitken, 1);
  EXPECT_LT(itAitken, o.max_iterations);
  EXPECT_GT(itIqn, 1);
  EXPECT_LT(itIqn, o.max_iterations);
  ASSERT_GT(std::abs(yExplicit), 1e-6);
  ASSERT_GT(std::abs(yAitken), 1e-6);
  // The two implicit schemes solve the same fixed point: their heaves agree
  // to the tolerance (1e-6 of the displacement, times a margin of 10).
  EXPECT_NEAR(yIqn, yAitken, 1e-5 * std::abs(yAitken));
}

/// The spring plate driven for windows [from, to) of length dt, its state
/// (y, vy) carried in and out; the forces of each window appended to
/// `forces`, the most sub-iterations of a window in *maxIterations. A
/// light plate (0.3 kg/m, a tenth of the examples'; added mass ~8 kg/m) on
/// a stiff spring: explicit staggering is still stable at the fluid's dt,
/// and the fixed point needs several sub-iterations.
void drive(fsi::Participant& p, int from, int to, double& y, double& vy,
           std::vector<double>& forces, double dt, int* maxIterations) {
  std::vector<double> f(8), u(8, 0.0), v(8, 0.0);
  const double m = 0.3, k = 2000.0, g = 9.81;
  double ySaved = y, vSaved = vy;
  for (int n = from; n < to;) {
    if (p.requiresWritingCheckpoint()) ySaved = y, vSaved = vy;
    p.readForces(f);
    const double fy = f[1] + f[3] + f[5] + f[7];
    const double w = std::sqrt(k / m), yeq = (fy - m * g) / k, d = y - yeq;
    y = yeq + d * std::cos(w * dt) + (vy / w) * std::sin(w * dt);
    vy = vy * std::cos(w * dt) - d * w * std::sin(w * dt);
    for (int i = 1; i < 8; i += 2) u[i] = y, v[i] = vy;
    p.writeDisplacements(u);
    p.writeVelocities(v);
    p.advance(dt);
    if (p.requiresReadingCheckpoint()) {
      y = ySaved, vy = vSaved;
      continue;
    }
    forces.insert(forces.end(), f.begin(), f.end());
    if (maxIterations) *maxIterations = std::max(*maxIterations, p.iterations());
    ++n;
  }
}

// A restart of a coupled external code: the participant's checkpoint at
// window 15 of 30 (the plate's state saved beside it), read into a new
// participant, gives the same forces and heave for windows 15-30 to the
// bit, explicit and implicit (IQN-ILS, whose reused columns are part of
// the checkpoint).
TEST(Participant, CheckpointRestartRepeatsTheWindowsBitForBit) {
  for (auto scheme : {fsi::Coupling::Explicit, fsi::Coupling::IqnIls}) {
    fsi::InterfaceOptions o;
    o.coupling = scheme;
    o.tolerance = 1e-6;
    const std::string ck = ::testing::TempDir() + "/sphfsi_participant_ckpt.h5";
    std::vector<double> whole, first, resumed;
    double y = 0, vy = 0, y15 = 0, v15 = 0;
    {
      fsi::Participant p(kCase, o);
      p.setInterfaceMesh(kCorners, kSegments);
      p.initialize();
      drive(p, 0, 15, y, vy, first, 2e-4);
      p.writeCheckpoint(ck);
      y15 = y, v15 = vy;
      drive(p, 15, 30, y, vy, whole, 2e-4);
    }
    const double yEnd = y;
    fsi::Participant q(kCase, o);
    q.setInterfaceMesh(kCorners, kSegments);
    q.initialize();
    q.readCheckpoint(ck);
    y = y15, vy = v15;
    drive(q, 15, 30, y, vy, resumed, 2e-4);
    ASSERT_EQ(whole.size(), resumed.size());
    for (std::size_t i = 0; i < whole.size(); ++i) ASSERT_EQ(whole[i], resumed[i]) << i;
    EXPECT_EQ(y, yEnd);
    // Not another mesh's checkpoint.
    fsi::Participant r(kCase, o);
    r.setInterfaceMesh(std::vector<double>{0.15, 0.06, 0.25, 0.06, 0.2, 0.12},
                       std::vector<std::int64_t>{0, 1, 1, 2, 2, 0});
    r.initialize();
    EXPECT_ERROR(r.readCheckpoint(ck), Input, "a checkpoint of 4 interface nodes");
  }
}

/// The bytes of a file ("" when it cannot be read).
std::string bytesOf(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The API runs a case file as sphfsi run does (one driver, fsi::Driver):
// with a [[load_mesh]], probes and a solid, the files the command writes
// are written by the API too, byte for byte, the external structure held
// at rest in the dry corner (where no fluid particle sees it, so that it
// changes no sum; its own particles are in the API's frames, which are
// therefore not compared, and its loads file is the API's own).
TEST(Participant, RunsTheCaseAsTheCommandDoes) {
  namespace fs = std::filesystem;
  const std::string file = std::string(SPHFSI_SOURCE_DIR) + "/tests/data/api_and_command2d.toml";
  const fs::path base = fs::temp_directory_path() / ("sphfsi_api_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const fs::path cmdOut = base / "command", apiOut = base / "api";
  const std::string cmd = std::string(SPHFSI_COMMAND) + " run " + file + " --threads 2 -o " +
                          cmdOut.string() + " > " + (base / "command.log").string();
  fs::create_directories(base);
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  {
    fsi::InterfaceOptions o;
    o.name = "dry_box";
    o.output = apiOut.string();
    o.threads = 2;
    fsi::Participant p(file, o);
    // A square 4 cm on a side, above the water and away from the walls.
    p.setInterfaceMesh(std::vector<double>{0.15, 0.3, 0.19, 0.3, 0.19, 0.34, 0.15, 0.34},
                       kSegments);
    p.initialize();
    std::vector<double> zero(8, 0.0), f(8);
    while (p.isCouplingOngoing()) {
      p.readForces(f);
      p.writeDisplacements(zero);
      p.writeVelocities(zero);
      p.advance(p.fluidTimeStepSize());
    }
    p.finalize();
  }
  std::vector<std::string> same{"probes.csv",
                                "diagnostics.csv",
                                "api_and_command2d.pvd",
                                "loads/plate.csv",
                                "loads/plate.h5",
                                "loads/plate_motion.csv",
                                "loads/post.csv",
                                "loads/post.h5",
                                "loads/plate_fe_nodal.csv",
                                "loads/plate_fe_nodal.h5",
                                "loads/plate_fe_nodal.mesh",
                                "solids/post.csv"};
  for (int k = 0; k < 3; ++k)
    same.push_back("frames/api_and_command2d_post_00000" + std::to_string(k) + ".vtu");
  for (const std::string& rel : same) {
    const std::string a = bytesOf(cmdOut / rel), b = bytesOf(apiOut / rel);
    EXPECT_FALSE(a.empty()) << rel << " is missing from the command's run";
    EXPECT_TRUE(a == b) << rel << " differs between the command and the API";
  }
  // The API's own: its interface's loads, and the run's log.
  EXPECT_TRUE(fs::exists(apiOut / "loads" / "dry_box.csv"));
  const std::string log = bytesOf(apiOut / "log.txt");
  EXPECT_NE(log.find("interface 'dry_box'"), std::string::npos) << log;
  EXPECT_NE(log.find("done      t = 0.02 s"), std::string::npos) << log;
  if (!::testing::Test::HasFailure()) fs::remove_all(base);  // kept to look at otherwise
}

}  // namespace
