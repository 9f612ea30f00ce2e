// Dry dam break (2D) against Martin & Moyce (1952): the shipped case
// dambreak2d through the driver, as sphfsi run runs it; its probes.csv
// (the front probe) read back. Metric (data/validation/dambreak2d): the
// front x/a at T = t sqrt(2g/a) = 1.0, 1.5, 2.0, 2.5 after one fitted time
// shift |dT| <= 0.3; bound 5 % at each.
#include <gtest/gtest.h>

#include <cmath>

#include "support/Validation.hpp"

namespace {

TEST(DamBreak2D, FrontMatchesMartinMoyce) {
  const sphtest::ShippedRun r = sphtest::runShipped("dambreak2d");
  ASSERT_TRUE(r.complete);
  const sph::CaseParams& p = r.c.fluid;
  const double a = p.fluid_blocks.at(0).box.max[0] - p.fluid_blocks.at(0).box.min[0];
  const double g = 9.81, scale = std::sqrt(2.0 * g / a);
  const double tankLength = p.walls.at(0).box.max[0];
  ASSERT_GE(tankLength, 5.0 * a);  // room for the front up to T = 3
  ASSERT_GE(p.numerics.end_time * scale, 3.0);

  // The default case runs within its own assumptions: no warning in its
  // log (c0 >= 10 v_max, the flow's speed judged by all but its fastest
  // 0.1 % of particles, a splash's spray).
  const std::string log = sphtest::fileText(r.dir / "log.txt");
  EXPECT_EQ(log.find("warning"), std::string::npos) << log;
  const sphtest::Table probes = sphtest::readCsv((r.dir / "probes.csv").string());
  const std::vector<double> t = sphtest::column(probes, "t"), x = sphtest::column(probes, "front");
  std::vector<double> T, X;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] * scale > 3.0) break;
    T.push_back(t[k] * scale);
    X.push_back(x[k] / a);
  }
  ASSERT_GT(T.size(), 100u);
  // The front has not reached the far wall at T = 3 (the probe reads up to
  // dp/2 past the last particle, which the wall holds ~dp off it), and it
  // never recedes by more than dp/2 (the probe's resolution).
  EXPECT_LT(X.back() * a, tankLength - 2.0 * p.numerics.h_factor * p.numerics.spacing);
  for (std::size_t k = 1; k < X.size(); ++k)
    EXPECT_GT(X[k], X[k - 1] - 0.5 * p.numerics.spacing / a) << "front receded at T = " << T[k];

  const auto ref = sphtest::readCsv(
      sphtest::sourcePath("data/validation/dambreak2d/martin_moyce_1952_front_a2.25in_pysph.csv"));
  const std::vector<double> at{1.0, 1.5, 2.0, 2.5};
  auto errors = [&](double shift) {
    std::vector<double> e;
    for (double Tk : at) {
      const double xr = sphtest::interpolate(ref.cols[0], ref.cols[1], Tk);
      e.push_back(sphtest::interpolate(T, X, Tk - shift) / xr);
    }
    return e;
  };
  // One time shift, |dT| <= 0.3, by least squares on the relative errors.
  double best = 0.0, bestCost = INFINITY;
  for (int k = -60; k <= 60; ++k) {
    double cost = 0.0;
    for (double e : errors(0.005 * k)) cost += (e - 1.0) * (e - 1.0);
    if (cost < bestCost) bestCost = cost, best = 0.005 * k;
  }
  std::printf("dam break 2D (a/dp = %.0f): shift dT = %.3f\n", a / p.numerics.spacing, best);
  // The best shift lies inside the searched +-0.3, not clipped at its edge.
  sphtest::check(r, sphtest::absolute("time shift dT", best, 0.0, 0.3 - 0.005, ""));
  const std::vector<double> shifted = errors(best);
  for (std::size_t k = 0; k < at.size(); ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "front x/a at T = %.1f, shifted", at[k]);
    // 5 %: about the spread of the digitized experiments.
    sphtest::check(r, sphtest::relative(name, shifted[k], 1.0, 0.05, "Martin & Moyce's"));
  }
}

}  // namespace
