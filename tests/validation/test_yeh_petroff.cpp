// Dam-break bore on a square column (3D): the force on the column against
// the Yeh-Petroff experiment, at a resolution CI affords (dp = 2 cm).
//
// The metric is the (data/validation/yeh_petroff/README.md): one
// alignment on the time the force first exceeds 5 N, both series smoothed
// over 0.04 s. At dp = 2 cm the 1 cm wet bed becomes one 2 cm layer and the
// column is 6 particles wide. The shipped case (mDBC with mdbc_slip =
// "mirror_on_approach", q2 = 0.07) is run to 2 s and held to the issue's
// bounds, the peak's widened for the coarse bed (below); the paper's dynamic
// boundary and plain mDBC, the README's other tables, are held to what they
// do at this resolution.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fsi/Coupler.hpp>
#include <functional>

#include "support/CaseRun.hpp"

namespace {

struct Series {
  std::vector<double> t, f;
};

Series sorted(const sphtest::Table& tab) {
  std::vector<std::pair<double, double>> p;
  for (std::size_t k = 0; k < tab.cols[0].size(); ++k)
    p.emplace_back(tab.cols[0][k], tab.cols[1][k]);
  std::sort(p.begin(), p.end());
  Series s;
  for (auto [t, f] : p) s.t.push_back(t), s.f.push_back(f);
  return s;
}

/// Centred moving average over `w` seconds.
Series smooth(const Series& s, double w) {
  Series o{s.t, {}};
  for (double t : s.t) {
    double sum = 0, n = 0;
    for (std::size_t k = 0; k < s.t.size(); ++k)
      if (std::abs(s.t[k] - t) <= 0.5 * w) sum += s.f[k], n += 1;
    o.f.push_back(sum / n);
  }
  return o;
}

double firstAbove(const Series& s, double level) {
  for (std::size_t k = 0; k < s.t.size(); ++k)
    if (s.f[k] > level) return s.t[k];
  return NAN;
}

struct Metrics {
  double peak = -INFINITY, plateau = 0, fmin = INFINITY, tmin = 0;
};

Metrics metrics(const Series& s) {
  Metrics m;
  double n = 0;
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    const double t = s.t[k], f = s.f[k];
    if (t <= 2.0) m.peak = std::max(m.peak, f);
    if (t >= 0.55 && t <= 0.9) m.plateau += f, n += 1;
    if (t >= 1.0 && t <= 2.0 && f < m.fmin) m.fmin = f, m.tmin = t;
  }
  m.plateau /= n;
  return m;
}

/// The shipped case at dp = 2 cm with `adjust` applied to its parameters, run
/// to `end`: 5 ms averages of the streamwise load, as in loads/column.csv.
Series runCoarse(double end, const std::function<void(sph::CaseParams&)>& adjust = {}) {
  auto c = sphfsi::app::loadFullCase(sphtest::sourcePath("data/cases/yeh_petroff3d.toml"));
  c.fluid.numerics.spacing = 0.02;  // CI resolution
  if (adjust) adjust(c.fluid);
  c.fluid.output.probe_interval = 0.005;
  sph::validate(c.fluid);
  EXPECT_EQ(c.bodies.at(0).name, "column");
  fsi::Coupler<3> coupler(c.fluid, c.bodies);
  Series sim;
  fsi::LoadsAverage avg;
  double next = 0.005;
  while (coupler.time() < end) {
    const double dt = coupler.fluid().nextDt();
    coupler.step();
    avg.add(coupler.loads(0), dt);
    if (coupler.time() < next) continue;
    next += 0.005;
    sim.t.push_back(coupler.time() - 0.5 * avg.span());
    sim.f.push_back(avg.mean().force[0]);
    avg.reset();
  }
  return sim;
}

Series experiment() {
  return sorted(sphtest::readCsv(sphtest::sourcePath(
      "data/validation/yeh_petroff/yeh_petroff_force_raad_bidoae_fig18_pysph.csv")));
}

/// The figures for `sim`, with the experiment's beside them.
struct Comparison {
  double shift = 0, rms = 0;
  Metrics m, e;
};

Comparison compare(const Series& sim) {
  const Series exp = experiment();
  const Series es = smooth(exp, 0.04);
  Series ss = smooth(sim, 0.04);
  Comparison c;
  c.shift = firstAbove(es, 5.0) - firstAbove(ss, 5.0);
  for (double& t : ss.t) t += c.shift;
  c.m = metrics(ss), c.e = metrics(es);
  double sq = 0, n = 0;
  for (std::size_t k = 0; k < exp.t.size(); ++k) {
    if (exp.t[k] < 0.0 || exp.t[k] > 2.0) continue;
    const double d = sphtest::interpolate(ss.t, ss.f, exp.t[k]) - exp.f[k];
    if (std::isfinite(d)) sq += d * d, n += 1;
  }
  c.rms = std::sqrt(sq / n);
  std::printf(
      "shift %+.3f s; peak %.1f N (exp. %.1f, %+.0f %%); plateau %.1f N (exp. %.1f, %+.0f %%); "
      "minimum %.1f N at %.2f s (exp. %.1f N at %.2f s); RMS %.1f N (%.0f %% of the peak)\n",
      c.shift, c.m.peak, c.e.peak, 100 * (c.m.peak / c.e.peak - 1), c.m.plateau, c.e.plateau,
      100 * (c.m.plateau / c.e.plateau - 1), c.m.fmin, c.m.tmin, c.e.fmin, c.e.tmin, c.rms,
      100 * c.rms / c.e.peak);
  return c;
}

// The shipped case as it is. At this resolution (README, Validation) it
// gives peak +21 %, plateau -11 %, the trough of the 0.1 s average 0.02 s
// before the experiment's and RMS 11 % of the peak.
TEST(YehPetroff, ShippedCaseAtCoarseResolution) {
  const Series sim = runCoarse(2.0);
  std::printf("Yeh-Petroff (dp = 2 cm, shipped case): ");
  const Comparison c = compare(sim);
  EXPECT_LT(std::abs(c.shift), 0.3);  // the bore arrives on time
  // The 20 % on the peak is for the full run; the coarse bed layer
  // (2 cm, twice the experiment's) adds to the impact, held to 25 % here.
  EXPECT_NEAR(c.m.peak, c.e.peak, 0.25 * c.e.peak);
  EXPECT_NEAR(c.m.plateau, c.e.plateau, 0.15 * c.e.plateau);  // the 15 %
  EXPECT_LT(c.m.fmin, 0.0);                                   // the load turns negative
  EXPECT_LT(c.rms, 0.25 * c.e.peak);                          // the 25 %
  // The minimum's time, the 0.1 s. At 2 cm the 0.04 s average's
  // trough carries dips of a few rows (its minimum moves by 0.1 s between
  // 0.04 and 0.08 s windows, README), so the trough is taken from the 0.1 s
  // average of both series, aligned as above.
  Series s10 = smooth(sim, 0.1);
  for (double& t : s10.t) t += c.shift;
  EXPECT_NEAR(metrics(s10).tmin, metrics(smooth(experiment(), 0.1)).tmin, 0.1);
}

// The paper's dynamic boundary (the README's first table): the coarse run's
// plateau sits at +11 to +14 %, held to 20 %; its minimum comes on time; its
// impact peak is about twice the experiment's.
TEST(YehPetroff, DynamicBoundaryAtCoarseResolution) {
  const Series sim = runCoarse(2.0, [](sph::CaseParams& p) {
    p.numerics.boundary = sph::BoundaryType::Dynamic;
    p.numerics.mdbc_slip = sph::SlipMode::None;
    p.fluid.q2 = 0.02;
  });
  std::printf("Yeh-Petroff (dp = 2 cm, dynamic boundary, q2 = 0.02): ");
  const Comparison c = compare(sim);
  EXPECT_LT(std::abs(c.shift), 0.3);  // the bore arrives on time
  EXPECT_NEAR(c.m.plateau, c.e.plateau, 0.20 * c.e.plateau);
  EXPECT_NEAR(c.m.tmin, c.e.tmin, 0.1);  // the 0.1 s
  EXPECT_LT(c.m.fmin, 0.0);              // the load turns negative
  EXPECT_GT(c.m.peak, c.e.peak);         // the impact is not missed
}

// Plain mDBC (mdbc_slip = "none", q2 = 0.02): the dynamic boundary's
// cushion in front of the face is gone and the smoothed peak drops from
// 58.4 N to 35.0 N at this resolution (+16 % on the experiment's 30.1 N;
// +2 % at dp = 1.5 cm). The first 0.6 s hold the impact. Held to 25 % above
// (the coarse bed layer is 2 cm, twice the experiment's) and to no less
// than the experiment's (the impact is met).
TEST(YehPetroff, ImpactPeakWithMdbcAtCoarseResolution) {
  const Series sim = runCoarse(0.6, [](sph::CaseParams& p) {
    p.numerics.mdbc_slip = sph::SlipMode::None;
    p.fluid.q2 = 0.02;
  });
  const Series es = smooth(experiment(), 0.04);
  const Series ss = smooth(sim, 0.04);
  const double peak = *std::max_element(ss.f.begin(), ss.f.end());
  const double epeak = metrics(es).peak;
  std::printf("Yeh-Petroff (dp = 2 cm, mDBC): peak %.1f N (exp. %.1f, %+.0f %%)\n", peak, epeak,
              100 * (peak / epeak - 1));
  EXPECT_LT(peak, 1.25 * epeak);
  EXPECT_GT(peak, epeak);
}

}  // namespace
