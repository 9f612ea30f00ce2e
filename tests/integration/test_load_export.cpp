// Loads for other tools: a fixed plate in still water with its structural
// mesh (tests/data/plate2d.inp, CPE6) as a [[load_mesh]]. The nodal load
// history must sum to the body's force and moment at every output time to
// round-off, `sphfsi export-loads` must write a CalculiX fragment that ccx
// (Debian's calculix-ccx) runs in a static step, and ccx's deflection under
// it must be the project's own elastic solver's under the same nodal loads
// within 5 %.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fsi/ElasticSolid.hpp>
#include <fsi/LoadsH5.hpp>
#include <fsi/StructuralMesh.hpp>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

const std::string kSource = SPHFSI_SOURCE_DIR;
/// A file's text ("" when it cannot be read).
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const double kE = 1e8, kNu = 0.3;   // the plate's material in both solvers
const std::int64_t kMidNode = 103;  // (0.2, 0.09): mid-span on the mid-plane

int run(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

struct History {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

History read(const fs::path& p) {
  History h;
  fsi::readLoadsH5(p.string(), h.columns, h.rows);
  return h;
}

class LoadExport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One directory per process: ctest -j runs this suite's tests as
    // separate processes, each with this setup, at the same time.
    out_ = fs::current_path() / ("load_export_out_" + std::to_string(::getpid()));
    fs::remove_all(out_);
    ASSERT_EQ(run(std::string(SPHFSI_EXE) + " run -t 2 -o " + out_.string() + " " + kSource +
                  "/tests/data/loaded_plate2d.toml > " + out_.string() + ".log 2>&1"),
              0);
  }
  static void TearDownTestSuite() { fs::remove_all(out_); }  // the log stays
  static fs::path out_;
};
fs::path LoadExport::out_;

// Every row: sum_a f_a = F and sum_a (X_a - c) x f_a = M (the body's centre
// of mass c), to the round-off of summing ~200 particle forces through
// weights of order 1 (64 eps of the sum of |f|); and the resultant is the
// body's own loads file's (the same dt-weighted sums: to 1e-12).
TEST_F(LoadExport, NodalForcesSumToTheBodysForceAndMoment) {
  const History h = read(out_ / "loads/plate_fe_nodal.h5");
  const History body = read(out_ / "loads/plate.h5");
  const fsi::StructuralMesh mesh = fsi::readStructuralMesh(kSource + "/tests/data/plate2d.inp", 2);
  std::map<std::int64_t, fsi::Vec3> x;
  for (std::size_t a = 0; a < mesh.ids.size(); ++a) x[mesh.ids[a]] = mesh.nodes[a];
  ASSERT_EQ(h.columns[1], "Fx");
  ASSERT_EQ(h.rows.size(), body.rows.size());
  ASSERT_GE(h.rows.size(), 10u);  // t = 0 and every 0.02 s to 0.2 s
  const double cx = 0.2, cy = 0.09;
  for (std::size_t r = 0; r < h.rows.size(); ++r) {
    const auto& row = h.rows[r];
    double fx = 0, fy = 0, mz = 0, mag = 0;
    for (std::size_t c = 7; c + 1 < row.size(); c += 2) {
      const std::int64_t id = std::stoll(h.columns[c].substr(1));
      ASSERT_TRUE(x.count(id)) << h.columns[c];
      fx += row[c];
      fy += row[c + 1];
      mz += (x[id][0] - cx) * row[c + 1] - (x[id][1] - cy) * row[c];
      mag += std::abs(row[c]) + std::abs(row[c + 1]);
    }
    const double tol = 64 * 2.2e-16 * mag;
    EXPECT_NEAR(fx, row[1], tol) << "t = " << row[0];
    EXPECT_NEAR(fy, row[2], tol) << "t = " << row[0];
    EXPECT_NEAR(mz, row[6], 0.1 * tol) << "t = " << row[0];  // arms <= 0.1 m
    EXPECT_EQ(row[0], body.rows[r][0]);
    for (int k : {1, 2, 6}) EXPECT_NEAR(row[k], body.rows[r][k], 1e-12 * mag) << "col " << k;
  }
  // The buoyancy (39.2 N/m up) dominates the last rows.
  EXPECT_GT(h.rows.back()[2], 20.0);
  // A second load mesh of the same body keeps its own history: the same
  // rows at the same times, the first at t = 0.
  const History again = read(out_ / "loads/plate_fe_again_nodal.h5");
  ASSERT_EQ(again.rows.size(), h.rows.size());
  EXPECT_EQ(again.rows.front()[0], 0.0);
  for (std::size_t r = 0; r < h.rows.size(); ++r)
    EXPECT_EQ(again.rows[r], h.rows[r]) << "row " << r;
}

/// Node number -> (ux, uy) from the last displacement block of a ccx .dat.
std::map<std::int64_t, std::array<double, 2>> ccxDisplacements(const fs::path& dat) {
  std::ifstream in(dat);
  std::map<std::int64_t, std::array<double, 2>> u;
  std::string line;
  bool block = false;
  while (std::getline(in, line)) {
    if (line.find("displacements") != std::string::npos) {
      block = true;
      u.clear();
      continue;
    }
    std::istringstream s(line);
    std::int64_t id = 0;
    double ux = 0, uy = 0;
    if (block && (s >> id >> ux >> uy)) u[id] = {ux, uy};
  }
  return u;
}

/// The project's own static solution of the clamped plate under the nodal
/// forces of history row `row`: uy at the mid-span node.
double ownDeflection(const History& h, std::size_t row) {
  const fsi::StructuralMesh m = fsi::readStructuralMesh(kSource + "/tests/data/plate2d.inp", 2);
  fsi::SolidParams p;
  p.name = "plate";
  p.mesh = fsi::solidMesh(m);
  for (std::size_t e = 0; e < m.elementCount(); ++e)
    for (int j = 0; j < 3; ++j) {
      const std::size_t a = m.connectivity[e * 6 + j], b = m.connectivity[e * 6 + (j + 1) % 3];
      for (const auto& [name, x] : {std::pair{"xmin", 0.1}, std::pair{"xmax", 0.3}})
        if (std::abs(m.nodes[a][0] - x) < 1e-12 && std::abs(m.nodes[b][0] - x) < 1e-12)
          p.mesh.groups[name].push_back({e, {a, b}});
    }
  p.material = {fsi::MaterialParams::Model::Linear, kE, kNu, 1000.0};
  p.constraints = {{"xmin", {0, 0, 0}, 0.0}, {"xmax", {0, 0, 0}, 0.0}};
  fsi::ElasticSolid solid(p);
  std::map<std::int64_t, std::size_t> index;
  for (std::size_t a = 0; a < m.ids.size(); ++a) index[m.ids[a]] = a;
  std::vector<double> f(solid.dofs(), 0.0);
  for (std::size_t c = 7; c + 1 < h.columns.size(); c += 2) {
    const std::size_t a = index.at(std::stoll(h.columns[c].substr(1)));
    f[2 * a] = h.rows[row][c];
    f[2 * a + 1] = h.rows[row][c + 1];
  }
  solid.setNodalForces(f);
  solid.solveStatic(1);
  return solid.displacement()[2 * index.at(kMidNode) + 1];
}

// ccx runs the exported decks: one instant in a static step, and the whole
// history as amplitudes over a static step's total time (the same instant
// at its end) and over a dynamic step; its mid-span deflection is the project's solver's within 5 %
// (same mesh, same quadratic triangles: they differ only by ccx's plane
// strain expansion into wedges).
TEST_F(LoadExport, CalculixRunsTheExportedDeckAndAgreesWithTheOwnSolver) {
  ASSERT_EQ(run("command -v ccx > /dev/null"), 0)
      << "ccx not found: ./scripts/install-deps.sh installs Debian's calculix-ccx";
  const History h = read(out_ / "loads/plate_fe_nodal.h5");
  const double tLast = h.rows.back()[0];
  const fs::path dir = out_ / "ccx";
  fs::create_directories(dir);
  const std::string exe = SPHFSI_EXE;
  const std::string mesh = kSource + "/tests/data/plate2d.inp";
  ASSERT_EQ(run(exe + " export-loads " + out_.string() + " --mesh " + mesh + " --name plate_fe" +
                " --format calculix --time " + std::to_string(tLast) + " -o " +
                (dir / "static_loads.inp").string() + " > /dev/null"),
            0);
  ASSERT_EQ(run(exe + " export-loads " + out_.string() + " --mesh " + mesh + " --name plate_fe" +
                " --format calculix -o " + (dir / "history_loads.inp").string() + " > /dev/null"),
            0);
  auto deck = [&](const std::string& job, const std::string& loads, const std::string& step,
                  const std::string& procedure) {
    std::ofstream d(dir / (job + ".inp"));
    d << "*INCLUDE, INPUT=" << mesh << "\n*MATERIAL, NAME=EL\n*ELASTIC\n"
      << kE << ", " << kNu << "\n*DENSITY\n1000.\n*SOLID SECTION, ELSET=EALL, MATERIAL=EL\n1.\n"
      << "*BOUNDARY\nXMIN, 1, 2\nXMAX, 1, 2\n*STEP\n"
      << procedure << "\n"
      << step << "*INCLUDE, INPUT=" << (dir / loads).string()
      << "\n*NODE PRINT, NSET=MID\nU\n*END STEP\n";
  };
  // The complete decks sphfsi writes (--deck): static at the last instant,
  // and the whole history in a dynamic step at its own interval (DIRECT;
  // the plate's response is not compared: the fluid saw a rigid plate).
  for (const char* kind : {"static", "dynamic"})
    ASSERT_EQ(
        run(exe + " export-loads " + out_.string() + " --mesh " + mesh +
            " --name plate_fe --format calculix --deck " + kind + " --material " +
            std::to_string(kE) + "," + std::to_string(kNu) + ",1000 --fix XMIN,XMAX" +
            " --print MID -o " + (dir / (std::string(kind) + ".inp")).string() + " > /dev/null"),
        0)
        << kind;
  // The dynamic step's increment: the history's finest row interval (its
  // first, t = 0 to the middle of the first output interval).
  double finest = INFINITY;
  for (std::size_t k = 1; k < h.rows.size(); ++k)
    finest = std::min(finest, h.rows[k][0] - h.rows[k - 1][0]);
  const std::string dyn = slurp(dir / "dynamic.inp");
  EXPECT_NE(dyn.find(fmt::format("*DYNAMIC, DIRECT\n{:.12g}, ", finest)), std::string::npos) << dyn;
  EXPECT_NE(slurp(dir / "static.inp").find("*STATIC\n"), std::string::npos);
  // The fragment in a hand-made static step, in increments of 0.02 s to
  // the last output time: the amplitudes' value there.
  deck("history", "history_loads.inp", "0.02, " + std::to_string(tLast) + ", 1e-6, 0.02\n",
       "*STATIC");
  for (const char* job : {"static", "history", "dynamic"})
    ASSERT_EQ(run("cd " + dir.string() + " && ccx -i " + job + " > " + job + ".log 2>&1"), 0)
        << "ccx failed: see " << (dir / (std::string(job) + ".log")).string();
  const auto us = ccxDisplacements(dir / "static.dat");
  const auto uh = ccxDisplacements(dir / "history.dat");
  ASSERT_TRUE(us.count(kMidNode) && uh.count(kMidNode));
  EXPECT_TRUE(ccxDisplacements(dir / "dynamic.dat").count(kMidNode));
  const double own = ownDeflection(h, h.rows.size() - 1);
  const double ccx = us.at(kMidNode)[1];
  ASSERT_GT(std::abs(own), 1e-7);  // the buoyancy lifts it by ~5e-6 m
  EXPECT_NEAR(ccx, own, 0.05 * std::abs(own)) << "ccx " << ccx << " own " << own;
  // The history deck ends on the same loads (ccx prints 4 digits: 1e-3).
  EXPECT_NEAR(uh.at(kMidNode)[1], ccx, 1e-3 * std::abs(ccx));
  std::printf("mid-span deflection: ccx %.6e m, sphfsi's solver %.6e m (%+.3f %%)\n", ccx, own,
              100.0 * (ccx - own) / own);
}

}  // namespace
