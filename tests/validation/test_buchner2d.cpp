// The wall_pressure probe against Buchner's sensor (data/validation/
// buchner2d): the shipped buchner2d through the driver at dp = 1 cm = H/30
// (the shipped case is H/60), its sensors.csv read back: p_wall, on the far
// wall's face where the sensor is, as its interval means (the time average
// of every step's reading over each 2 ms output interval). Metrics as
// scripts/wall_pressure.py: the sustained pressure after the impact (mean
// p/(rho g H) over 4 <= T < 5.5, T = t sqrt(g/H)), the arrival (first T >= 2
// at which it reaches 0.1), the impact peak (the largest 2 ms mean over
// 2 <= T < 3.5, against the record's largest value there) and its impulse
// (the integral over the same window, reported), and that the impact is a
// peak above the sustained level.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "support/Validation.hpp"

namespace {

constexpr double kH = 0.3, kG = 9.81;

struct Metrics {
  double arrival = NAN, peak = -INFINITY, sustained = NAN, impulse = 0.0;
};

Metrics metricsOf(const std::vector<double>& T, const std::vector<double>& p) {
  Metrics m;
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < T.size(); ++i) {
    if (std::isnan(p[i])) continue;
    if (T[i] >= 2.0 && std::isnan(m.arrival) && p[i] >= 0.1) m.arrival = T[i];
    if (T[i] >= 2.0 && T[i] < 3.5) m.peak = std::max(m.peak, p[i]);
    if (T[i] >= 4.0 && T[i] < 5.5) sum += p[i], ++n;
    // The impulse: trapezoids between consecutive points in the window.
    if (i > 0 && T[i - 1] >= 2.0 && T[i] < 3.5 && !std::isnan(p[i - 1]))
      m.impulse += 0.5 * (p[i] + p[i - 1]) * (T[i] - T[i - 1]);
  }
  m.sustained = n > 0 ? sum / n : NAN;
  return m;
}

/// The run's p_wall sensor (sensors.csv, its interval means) in Buchner's
/// units: p/(rho g H) against T = t sqrt(g/H).
Metrics wallProbe(const sphtest::ShippedRun& r) {
  const sphtest::Table sensors = sphtest::readCsv((r.dir / "sensors.csv").string());
  const std::vector<double> t = sphtest::column(sensors, "t");
  const std::vector<double> pw = sphtest::column(sensors, "p_wall_mean");
  std::vector<double> T, P;
  for (std::size_t i = 0; i < t.size(); ++i) {
    T.push_back(t[i] * std::sqrt(kG / kH));
    P.push_back(pw[i] / (r.c.fluid.fluid.rho0 * kG * kH));
  }
  return metricsOf(T, P);
}

TEST(Buchner2D, WallPressureProbeReadsTheSensor) {
  const sphtest::ShippedRun r = sphtest::runShipped("buchner2d", {.spacing = 0.01});
  ASSERT_TRUE(r.complete);
  const Metrics sim = wallProbe(r);
  const sphtest::Table ref =
      sphtest::readCsv(sphtest::sourcePath("data/validation/buchner2d/buchner_2002_p_pysph.csv"));
  std::vector<std::pair<double, double>> pts;
  for (std::size_t i = 0; i < ref.cols.at(0).size(); ++i)
    pts.emplace_back(ref.cols[0][i], ref.cols[1][i]);
  std::sort(pts.begin(), pts.end());
  std::vector<double> Te, pe;
  for (const auto& [a, b] : pts) Te.push_back(a), pe.push_back(b);
  const Metrics exp = metricsOf(Te, pe);
  // 15 %: above the experiment's own variation over the window (0.51-0.56)
  // and three times this metric's spread under perturbations that change
  // no physics (+6 % and +3 % at H/60 before and after the steps were made
  // to land on frame times). The pressure probe dp in front of the wall
  // reads 26 % low here: the bound tells reading the wall from reading the
  // water beside it.
  sphtest::check(r, sphtest::relative("sustained p/(rho g H) over 4 <= T < 5.5", sim.sustained,
                                      exp.sustained, 0.15, "Buchner's"));
  // 0.3 in T (12 % of the arrival time): twice the +-5 % spread in time of
  // the dam-break front measurements the water brings here.
  sphtest::check(r, sphtest::absolute("arrival T (p/(rho g H) first >= 0.1)", sim.arrival,
                                      exp.arrival, 0.3, ""));
  // 20 %: issue 27's bound on the first peak. The record is one
  // repetition, digitized at points about 0.08 in T (14 ms) apart, so its
  // largest value is itself a coarse reading of the peak.
  sphtest::check(r, sphtest::relative("impact peak of the 2 ms means over 2 <= T < 3.5", sim.peak,
                                      exp.peak, 0.20, "Buchner's"));
  std::printf(
      "buchner2d: impact impulse (integral of p/(rho g H) dT over 2 <= T < 3.5) %.3f, "
      "Buchner's %.3f (%+.1f %%)\n",
      sim.impulse, exp.impulse, 100.0 * (sim.impulse / exp.impulse - 1.0));
}

// Regression guards (the code's own figures, not the experiment's bounds):
// the impact is a peak above the sustained level, and no fluid particle
// reaches the wall's surface. The impact's height is not bounded by the
// validation (a 2D WCSPH impact pressure depends on c0 and resolution:
// +67 % at H/60, +147 % at H/30).
TEST(Buchner2DRegression, ImpactIsAPeakAndNothingPenetrates) {
  const sphtest::ShippedRun r = sphtest::runShipped("buchner2d", {.spacing = 0.01});
  ASSERT_TRUE(r.complete);
  const Metrics sim = wallProbe(r);
  EXPECT_GT(sim.peak, 1.2 * sim.sustained);
  const sphtest::Table diag = sphtest::readCsv((r.dir / "diagnostics.csv").string());
  EXPECT_EQ(sphtest::column(diag, "penetrations").back(), 0.0);
}

}  // namespace
