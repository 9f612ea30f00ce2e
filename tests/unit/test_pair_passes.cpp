// The pair passes' variants (libsph/src/PairPasses.hpp): every instruction
// set this build has and this CPU runs gives the same rates, to the float
// round-off of the pair loops.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sph/Error.hpp>
#include <sph/Simulation.hpp>
#include <string>

#include "PairPasses.hpp"
#include "TestUtil.hpp"

namespace {

using sph::detail::PairPasses;

template <int D>
void variantsAgree(sph::KernelType kernel) {
  // A jittered cloud with walls and random velocities, sorted by the
  // simulation's construction (every pass reads sorted particles).
  sph::CaseParams prm = sphtest::params(D, 0.05, kernel);
  prm.fluid.q1 = 0.1;
  prm.fluid.q2 = 1.0;
  prm.fluid.viscosity = 1e-3;
  prm.fluid.boundary_viscosity = 1.0;
  prm.numerics.density_diffusion = 0.1;
  const sph::Simulation<D> sim(prm, sphtest::cloud<D>(D == 2 ? 24 : 10, 0.05, 3, true));
  const sph::detail::PassParams pp = sph::detail::passParams(prm, sim.eos(), sim.h());
  const std::vector<std::string> isas = sph::detail::pairPassesIsas();
  ASSERT_FALSE(isas.empty());
  struct Rates {
    std::array<std::vector<double>, D> a;
    std::vector<double> full, continuity;  // drho of the full evaluation, of the continuity pass
  };
  std::vector<Rates> out;
  for (const std::string& isa : isas) {
    sph::Particles<D> P = sim.particles();
    for (auto& a : P.a) std::fill(a.begin(), a.end(), 0.0);  // the pass must set them
    const auto passes = sph::detail::makePairPasses<D>(isa);
    std::array<std::vector<double>, D> fp, fv;
    passes->pack(P, &pp.eos, 1);
    passes->rates(P, sim.grid(), pp, fp, fv);
    Rates r{P.a, P.drho, {}};
    passes->pack(P, nullptr, 1);  // the same order: velocities and densities only
    passes->density(P, sim.grid(), pp);
    r.continuity = P.drho;
    out.push_back(std::move(r));
  }
  // Against the scale of each field (its largest value): the loops sum
  // 50-300 float terms in an order that depends on the vector width, so
  // the variants agree to ~1e-5 of it (float eps 6e-8 times the terms).
  auto agree = [&](const std::vector<double>& ref, const std::vector<double>& got,
                   const std::string& what) {
    double scale = 0.0;
    for (double x : ref) scale = std::max(scale, std::abs(x));
    ASSERT_GT(scale, 0.0) << what;
    ASSERT_EQ(got.size(), ref.size()) << what;
    for (std::size_t i = 0; i < ref.size(); ++i)
      ASSERT_NEAR(got[i], ref[i], 1e-5 * scale) << what << ", particle " << i;
  };
  for (std::size_t k = 1; k < out.size(); ++k) {
    for (int d = 0; d < D; ++d) agree(out[0].a[d], out[k].a[d], isas[k] + " acceleration");
    agree(out[0].full, out[k].full, isas[k] + " density rate");
    agree(out[0].continuity, out[k].continuity, isas[k] + " continuity pass");
  }
  // Each pass must have done something: a plain copy would agree too. The
  // simulation's own evaluation (the same constants) is the reference.
  for (int d = 0; d < D; ++d) {
    EXPECT_NE(out[0].a[d], std::vector<double>(out[0].a[d].size(), 0.0))
        << "the accelerations were not evaluated";
    agree(sim.particles().a[d], out[0].a[d], isas[0] + " acceleration against the simulation's");
  }
}

TEST(PairPasses, EveryVariantGivesTheSameRates2D) { variantsAgree<2>(sph::KernelType::WendlandC2); }
TEST(PairPasses, EveryVariantGivesTheSameRates3D) {
  variantsAgree<3>(sph::KernelType::CubicSpline);
}

TEST(PairPasses, AnUnknownVariantIsRefused) {
  try {
    sph::detail::makePairPasses<2>("avx9");
    FAIL() << "avx9 was accepted";
  } catch (const sph::Error& e) {
    // The message names the variants the build has (the first it lists is
    // one that this CPU runs, or the only one).
    const std::string msg = e.what();
    EXPECT_NE(msg.find("avx9"), std::string::npos) << msg;
    EXPECT_NE(msg.find("only"), std::string::npos) << msg;
    EXPECT_NE(msg.find(sph::detail::pairPassesIsas().back()), std::string::npos) << msg;
  }
}

}  // namespace
