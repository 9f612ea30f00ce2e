// Dam break over a wet bed (2D, the Janosi geometry): bore-front speed
// against Stoker's shallow-water solution over 0.6-1.2 s.
#include <gtest/gtest.h>

#include <cmath>

#include "support/CaseRun.hpp"

namespace {

/// Stoker's intermediate depth h2 for upstream depth h1 and bed depth h0:
/// the root of the matching condition between the rarefaction
/// (u2 = 2 (c1 - c2)) and the bore (momentum jump), by bisection.
double stokerDepth(double h1, double h0, double g) {
  auto u2 = [&](double h2) { return 2.0 * (std::sqrt(g * h1) - std::sqrt(g * h2)); };
  // Bore: u2 = (h2 - h0) sqrt(g (h2 + h0) / (2 h2 h0)).
  auto f = [&](double h2) { return u2(h2) - (h2 - h0) * std::sqrt(g * (h2 + h0) / (2 * h2 * h0)); };
  double lo = h0, hi = h1;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(WetBed2D, BoreSpeedMatchesStoker) {
  const double g = 9.81, H = 0.15, d = 0.018;
  const double h2 = stokerDepth(H, d, g);
  const double u2 = 2.0 * (std::sqrt(g * H) - std::sqrt(g * h2));
  const double s = u2 * h2 / (h2 - d);
  // The same figures as data/validation/wetbed2d/stoker_bore.csv (3 digits).
  EXPECT_NEAR(h2, 0.0634, 5e-5);
  EXPECT_NEAR(s, 1.186, 5e-4);

  sph::CaseParams p = sphtest::shippedCase("wetbed2d");
  ASSERT_EQ(p.probes.at(0).name, "bore_front");
  EXPECT_NEAR(p.probes.at(0).min_height, 0.5 * (d + h2), 0.002);
  sph::Simulation<2> sim(p);
  const auto series = sphtest::runSampled(sim, 1.2, 0.005);

  // Least-squares line through the front position over 0.6 <= t <= 1.2 s.
  double st = 0, sx = 0, stt = 0, stx = 0, n = 0;
  for (std::size_t k = 0; k < series.t.size(); ++k) {
    const double t = series.t[k], x = series.probe[0][k];
    if (t < 0.6 || t > 1.2) continue;
    ASSERT_TRUE(std::isfinite(x)) << "no bore front at t = " << t;
    st += t, sx += x, stt += t * t, stx += t * x, n += 1;
  }
  const double speed = (n * stx - st * sx) / (n * stt - st * st);
  std::printf("wet bed: bore speed %.3f m/s over 0.6-1.2 s, Stoker %.3f m/s (%+.1f %%)\n", speed, s,
              100 * (speed - s) / s);
  // 15 %: the bound (finite gate opening, 2D turbulent flow near the gate).
  EXPECT_NEAR(speed, s, 0.15 * s);
}

}  // namespace
