// Dam break over a wet bed (2D, the Janosi geometry), the shipped case
// through the driver: the bore front (probes.csv) against Stoker's
// shallow-water solution over 0.6-1.2 s, by its speed (the published
// metric, a fitted slope) and by its position (RMS and mean error against
// the distance travelled). The front probe jumps by a few cm where the
// breaking bore throws water ahead or a crest drops below the probe's
// height, and a slope fitted over 0.6 s turns one such jump into 5-10 % of
// speed (between builds it read -3 % to -15 %); the position error takes
// such a jump for what it is, a few cm out of a metre.
#include <gtest/gtest.h>

#include <cmath>

#include "support/Validation.hpp"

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

TEST(WetBed2D, BoreFrontFollowsStoker) {
  const double g = 9.81, H = 0.15, d = 0.018;
  const double h2 = stokerDepth(H, d, g);
  const double u2 = 2.0 * (std::sqrt(g * H) - std::sqrt(g * h2));
  const double s = u2 * h2 / (h2 - d);
  // The same figures as data/validation/wetbed2d/stoker_bore.csv (3 digits).
  EXPECT_NEAR(h2, 0.0634, 5e-5);
  EXPECT_NEAR(s, 1.186, 5e-4);

  const sphtest::ShippedRun r = sphtest::runShipped("wetbed2d");
  ASSERT_TRUE(r.complete);
  const sph::CaseParams& p = r.c.fluid;
  ASSERT_EQ(p.probes.at(0).name, "bore_front");
  EXPECT_NEAR(p.probes.at(0).min_height, 0.5 * (d + h2), 0.002);
  ASSERT_GE(p.numerics.end_time, 1.2);
  const sphtest::Table probes = sphtest::readCsv((r.dir / "probes.csv").string());
  const std::vector<double> times = sphtest::column(probes, "t");
  const std::vector<double> front = sphtest::column(probes, "bore_front");

  // Stoker's front leaves the gate (x = 0.38 m) at t = 0 and runs at s.
  const double gate = 0.38;
  double sq = 0, bias = 0, travel = 0, n = 0;
  double st = 0, sx = 0, stt = 0, stx = 0;  // the least-squares speed
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double t = times[k], x = front[k];
    if (t < 0.6 || t > 1.2) continue;
    ASSERT_TRUE(std::isfinite(x)) << "no bore front at t = " << t;
    const double e = x - (gate + s * t);
    sq += e * e, bias += e, travel += s * t, n += 1;
    st += t, sx += x, stt += t * t, stx += t * x;
  }
  const double rms = std::sqrt(sq / n), mean = bias / n;
  travel /= n;
  const double speed = (n * stx - st * sx) / (n * stt - st * st);
  // The front's position over the window against the distance Stoker's
  // front has travelled: 5 %. The gate, lifted at 1.5 m/s, takes 0.1 s to
  // clear the reservoir's depth, which Stoker's instantaneous release does
  // not have (up to ~0.05 s, 6 cm, of delay), and the breaking front is not
  // the shallow-water jump (it leads or trails it by a few dp).
  sphtest::check(r, sphtest::atMost("front position RMS error over 0.6-1.2 s, of the travel",
                                    rms / travel, 0.05));
  sphtest::check(r, sphtest::atMost("front position mean error over 0.6-1.2 s, of the travel",
                                    std::abs(mean) / travel, 0.05));
  // The bore speed, a least-squares line through the front over the same
  // window: 15 % (data/validation/wetbed2d/README.md: the flow is 2D and
  // turbulent near the gate, which opens in finite time). The front probe
  // jumps by a few cm where the breaking bore throws water ahead, so the
  // fitted slope scatters by several per cent from build to build.
  sphtest::check(
      r, sphtest::relative("bore speed over 0.6-1.2 s", speed, s, 0.15, "Stoker's 1.186 m/s"));
}

}  // namespace
