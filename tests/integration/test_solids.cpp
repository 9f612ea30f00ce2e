// Elastic solids coupled with the fluid, end to end:
//  - implicit coupling on a light structure: the rubber gate of
//    data/cases/elastic_gate2d.toml at rho_s = 10 kg/m^3 (1 % of the
//    water's), explicit against Aitken and IQN-ILS sub-iterations;
//  - the command's solid outputs: .vtu frames listed in the .pvd beside the
//    particles, with the arrays the case-file page promises.
#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fsi/Coupler.hpp>
#include <fstream>
#include <sstream>

#include "support/CaseRun.hpp"

namespace fs = std::filesystem;

namespace {

struct LightRun {
  double maxSpeed = 0.0;  ///< largest |v_x| of the free end [m/s]
  double ux = 0.0;        ///< free end's displacement at the end [m]
  double meanIterations = 0.0;
  int maxIterations = 0;
  bool allConverged = true;
};

LightRun runLight(fsi::Coupling scheme) {
  fsi::Case c = fsi::loadFullCase(sphtest::sourcePath("data/cases/elastic_gate2d.toml"));
  c.fluid.numerics.spacing = 0.0025;
  c.fluid.numerics.end_time = 0.04;
  c.solids.at(0).solid.material.density = 10.0;
  c.solids.at(0).coupling = scheme;
  fsi::Coupler<2> coupler(c.fluid, c.bodies, c.solids);
  LightRun r;
  long steps = 0, its = 0;
  while (coupler.time() < c.fluid.numerics.end_time) {
    coupler.step();
    ++steps;
    its += coupler.iterations();
    r.maxIterations = std::max(r.maxIterations, coupler.iterations());
    r.allConverged = r.allConverged && coupler.converged();
    fsi::Vec3 u, v;
    coupler.solid(0).probe(0, u, v);
    r.maxSpeed = std::max(r.maxSpeed, std::abs(v[0]));
    r.ux = u[0];
  }
  r.meanIterations = static_cast<double>(its) / static_cast<double>(steps);
  return r;
}

TEST(ImplicitCoupling, StabilisesALightGate) {
  const LightRun ex = runLight(fsi::Coupling::Explicit);
  const LightRun ai = runLight(fsi::Coupling::Aitken);
  const LightRun qn = runLight(fsi::Coupling::IqnIls);
  std::printf(
      "  rho_s = 10: explicit max |vx| %.2f m/s; Aitken %.3f m/s, %.2f iterations/step "
      "(max %d); IQN-ILS %.3f m/s, %.2f (max %d); ux at 0.04 s %.2f / %.2f / %.2f mm\n",
      ex.maxSpeed, ai.maxSpeed, ai.meanIterations, ai.maxIterations, qn.maxSpeed, qn.meanIterations,
      qn.maxIterations, 1000 * ex.ux, 1000 * ai.ux, 1000 * qn.ux);
  // The explicit scheme's added-mass instability: the free end's speed
  // jumps to many times the flow's (sqrt(2 g H) = 1.7 m/s); implicit
  // sub-iterations keep it to the flow's scale.
  EXPECT_GT(ex.maxSpeed, 5.0);
  EXPECT_LT(ai.maxSpeed, 2.0);
  EXPECT_LT(qn.maxSpeed, 2.0);
  EXPECT_TRUE(ai.allConverged);
  EXPECT_TRUE(qn.allConverged);
  // IQN-ILS needs fewer sub-iterations than Aitken (reuse of past steps).
  EXPECT_LT(qn.meanIterations, ai.meanIterations);
  // Both converge to the same motion: within 1e-4 of the displacement per
  // step, accumulated over the run; 2 % bounds it with the fluid's own
  // sensitivity to the interface's last digits.
  EXPECT_NEAR(qn.ux / ai.ux, 1.0, 0.02);
}

// advance_every = 3: the solid steps once per three fluid steps, ahead of
// the fluid by less than the window; its motion stays that of the solid
// stepping with the fluid (advance_every = 1) to the lag's effect.
TEST(FluidSubcycling, TheSolidAdvancesOncePerWindow) {
  auto run = [](int every, double& ux, double& ahead, double& maxAhead) {
    fsi::Case c = fsi::loadFullCase(sphtest::sourcePath("data/cases/elastic_gate2d.toml"));
    c.fluid.numerics.spacing = 0.0025;
    c.solids.at(0).advance_every = every;
    fsi::Coupler<2> coupler(c.fluid, c.bodies, c.solids);
    maxAhead = 0.0;
    double dtMax = 0.0;
    while (coupler.time() < 0.03) {
      dtMax = std::max(dtMax, coupler.fluid().nextDt());
      coupler.step();
      maxAhead = std::max(maxAhead, (coupler.solid(0).time() - coupler.time()) / dtMax);
    }
    fsi::Vec3 u, v;
    coupler.solid(0).probe(0, u, v);
    ux = u[0];
    ahead = coupler.solid(0).time() - coupler.time();
  };
  double ux1 = 0, ux3 = 0, ahead1 = 0, ahead3 = 0, max1 = 0, max3 = 0;
  run(1, ux1, ahead1, max1);
  run(3, ux3, ahead3, max3);
  std::printf(
      "  advance_every 1: ux %.3f mm, solid ahead by at most %.3g dt; 3: ux %.3f mm, at most "
      "%.3g dt\n",
      1000 * ux1, max1, 1000 * ux3, max3);
  EXPECT_NEAR(max1, 0.0, 1e-9);  // in step with the fluid (to round-off in the time sums)
  EXPECT_GT(max3, 1.5);          // a window ahead: 2 steps after its start...
  EXPECT_LE(max3, 3.0 + 1e-9);   // ...never more than the window
  // The free end has opened by ~9 mm at 0.03 s; the window's lag moves it
  // by a few tenths of a mm (1.6 mm at 0.03 s for 4 steps, the page's
  // figure): 15 % bounds it.
  EXPECT_NEAR(ux3 / ux1, 1.0, 0.15);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(SolidOutputs, FramesAreListedBesideTheParticlesWithTheirArrays) {
  const fs::path out = fs::path(::testing::TempDir()) / "sphfsi_solid_outputs";
  fs::remove_all(out);
  const fs::path caseFile = out.string() + ".toml";
  {
    std::ifstream in(sphtest::sourcePath("data/cases/elastic_gate2d.toml"));
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    auto replace = [&](const std::string& a, const std::string& b) {
      const auto k = text.find(a);
      ASSERT_NE(k, std::string::npos) << a;
      text.replace(k, a.size(), b);
    };
    replace("spacing = 0.001", "spacing = 0.0025");
    replace("end_time = 0.4", "end_time = 0.02");
    std::ofstream(caseFile) << text;
  }
  const std::string cmd = std::string(SPHFSI_EXE) + " run " + caseFile.string() + " -o " +
                          out.string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string pvd = slurp(out / "elastic_gate2d.pvd");
  // Frames at 0, 0.01, 0.02 s: a particle part and a solid part each.
  for (int k = 0; k < 3; ++k) {
    EXPECT_NE(
        pvd.find("part=\"0\" file=\"frames/elastic_gate2d_00000" + std::to_string(k) + ".vtp\""),
        std::string::npos);
    EXPECT_NE(pvd.find("part=\"1\" file=\"frames/elastic_gate2d_gate_00000" + std::to_string(k) +
                       ".vtu\""),
              std::string::npos);
  }
  vtkNew<vtkXMLUnstructuredGridReader> r;
  r->SetFileName((out / "frames/elastic_gate2d_gate_000002.vtu").string().c_str());
  r->Update();
  vtkUnstructuredGrid* g = r->GetOutput();
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->GetNumberOfCells(), 40);    // 2 x 20 Quad9
  EXPECT_EQ(g->GetNumberOfPoints(), 205);  // 5 x 41 nodes
  EXPECT_EQ(g->GetCellType(0), 28);        // VTK_BIQUADRATIC_QUAD
  for (const char* name :
       {"displacement", "velocity", "green_lagrange_strain", "cauchy_stress", "von_mises"})
    EXPECT_NE(g->GetPointData()->GetArray(name), nullptr) << name;
  EXPECT_EQ(g->GetPointData()->GetArray("cauchy_stress")->GetNumberOfComponents(), 6);
  // The water has pushed the gate open (+x) by 0.02 s.
  double range[2];
  g->GetPointData()->GetArray("displacement")->GetRange(range, 0);
  EXPECT_GT(range[1], 1e-3);
  // The solid's series: energies and the tip probe.
  const sphtest::Table t = sphtest::readCsv((out / "solids/gate.csv").string());
  ASSERT_EQ(t.names.size(), 9u);
  EXPECT_EQ(t.names[1], "kinetic_energy");
  EXPECT_EQ(t.names[3], "tip_ux");
  EXPECT_GT(t.cols[2].back(), 0.0);  // strain energy
  EXPECT_TRUE(fs::exists(out / "loads/gate.csv"));
  fs::remove_all(out);
  fs::remove(caseFile);
}

}  // namespace
