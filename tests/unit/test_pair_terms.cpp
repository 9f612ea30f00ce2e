// The pair terms of each equation on their own (libsph/src/PairTerms.hpp),
// over hand-made neighbour buffers, without a simulation around them.
#include <gtest/gtest.h>

#include <cmath>
#include <sph/Eos.hpp>
#include <vector>

#include "Ordering.hpp"
#include "PairTerms.hpp"

namespace {

using namespace sph::detail;

struct Neighbour {
  double x, y, vx, vy, rho, m, fluid;
};

constexpr double kH = 0.013, kC0 = 20.0, kRho0 = 1000.0;

/// A 2D buffer of `nb`, positions relative to `origin`, padded as fillBuffer
/// pads (massless, far away) to a multiple of kSimdPad.
NeighborBuffer<2> buffer(const std::vector<Neighbour>& nb, const double* origin,
                         const sph::Murnaghan& eos) {
  NeighborBuffer<2> B;
  B.ensure(nb.size() + kSimdPad);
  std::size_t k = 0;
  for (const Neighbour& n : nb) {
    B.x[0][k] = Real(n.x - origin[0]);
    B.x[1][k] = Real(n.y - origin[1]);
    B.v[0][k] = Real(n.vx);
    B.v[1][k] = Real(n.vy);
    B.rho[k] = Real(n.rho);
    B.prho2[k] = Real(eos.pressure(n.rho) / (n.rho * n.rho));
    B.c[k] = Real(eos.soundSpeed(n.rho));
    B.m[k] = Real(n.m);
    B.fluid[k] = Real(n.fluid);
    ++k;
  }
  const std::size_t padded = (k + kSimdPad - 1) / kSimdPad * kSimdPad;
  for (; k < padded; ++k) {
    B.x[0][k] = B.x[1][k] = kFar;
    B.v[0][k] = B.v[1][k] = 0;
    B.rho[k] = 1;
    B.prho2[k] = B.c[k] = B.m[k] = B.fluid[k] = 0;
  }
  B.n = padded;
  return B;
}

Target<2> targetOf(const Neighbour& n, const double* origin, const sph::Murnaghan& eos) {
  Target<2> t;
  t.x[0] = Real(n.x - origin[0]);
  t.x[1] = Real(n.y - origin[1]);
  t.v[0] = Real(n.vx);
  t.v[1] = Real(n.vy);
  t.rho = Real(n.rho);
  t.prho2 = Real(eos.pressure(n.rho) / (n.rho * n.rho));
  t.c = Real(eos.soundSpeed(n.rho));
  return t;
}

PairConsts consts(double q1, double q2, double mu, double delta, double gy) {
  return {Real(kH),
          Real(0.01 * kH * kH),
          Real(4 * kH * kH),
          Real(q1),
          Real(q2),
          Real(2 * mu),
          Real(1),
          Real(2 * delta * kH * kC0),
          Real(kRho0 / (kC0 * kC0)),
          Real(0),
          Real(gy),
          Real(0)};
}

sph::Murnaghan eos() {
  sph::FluidParams f;
  f.sound.c0 = kC0;
  return sph::makeEos(f);
}

// Momentum (5) with the artificial (6)-(7) and laminar viscosity: the
// pair's forces are equal and opposite (m_i a_i = -m_j a_j), so a fluid's
// momentum changes only by gravity and the walls. An approaching pair at
// different densities and masses, so that every term is non-zero.
TEST(PairTerms, MomentumOfAPairIsEqualAndOpposite) {
  const auto E = eos();
  const Neighbour i{0.0, 0.0, 0.3, -0.1, 1004.0, 0.10, 1},
      j{0.008, 0.005, -0.2, 0.1, 998.0, 0.12, 1};
  const double o[2] = {i.x, i.y};
  const PairConsts pc = consts(0.1, 0.02, 1e-3, 0.0, 0.0);
  const sph::CubicSpline<2, Real> kern(kH);
  double ai[2], aj[2], di, dj;
  fluidRates<2, false, true>(kern, pc, buffer({j}, o, E), targetOf(i, o, E), ai, di);
  fluidRates<2, false, true>(kern, pc, buffer({i}, o, E), targetOf(j, o, E), aj, dj);
  for (int d = 0; d < 2; ++d) {
    ASSERT_GT(std::abs(ai[d]), 1e-3);
    // Single precision: a few float roundings of each term.
    EXPECT_NEAR(i.m * ai[d], -j.m * aj[d], 1e-5 * std::abs(i.m * ai[d])) << d;
  }
  // Continuity: the pair approaches, so both compress, each at m_j F v_ij.x_ij.
  EXPECT_GT(di, 0.0);
  EXPECT_GT(dj, 0.0);
  EXPECT_NEAR(di / j.m, dj / i.m, 1e-5 * di / j.m);
}

// Without viscosity the full evaluation leaves the laminar terms out
// (Laminar = false): the same rates as with them at zero viscosity, to the
// float rounding of a different contraction of the sums (each term once).
TEST(PairTerms, WithoutViscosityTheLaminarTermsAreLeftOut) {
  const auto E = eos();
  std::vector<Neighbour> nb;
  for (int a = -2; a <= 2; ++a)
    for (int b = -2; b <= 2; ++b)
      if (a || b)
        nb.push_back({0.01 * a + 0.001 * b, 0.01 * b, 0.1 * a, -0.1 * b, 1000.0 + a, 0.1, 1});
  const Neighbour i{0.0, 0.0, 0.3, -0.4, 1002.0, 0.1, 1};
  const double o[2] = {i.x, i.y};
  const PairConsts pc = consts(0.1, 0.02, 0.0, 0.0, 0.0);
  const sph::WendlandC2<2, Real> kern(kH);
  double a1[2], a0[2], d1, d0;
  const Real mu1 =
      fluidRates<2, false, true>(kern, pc, buffer(nb, o, E), targetOf(i, o, E), a1, d1);
  const Real mu0 =
      fluidRates<2, false, false>(kern, pc, buffer(nb, o, E), targetOf(i, o, E), a0, d0);
  for (int d = 0; d < 2; ++d) {
    ASSERT_GT(std::abs(a1[d]), 1e-3);
    EXPECT_NEAR(a0[d], a1[d], 1e-5 * std::abs(a1[d])) << d;  // 24 float terms, 1e-7 each
  }
  EXPECT_EQ(d0, d1);  // continuity is the same sum
  EXPECT_EQ(mu0, mu1);
}

// Continuity with every particle moving alike: no density change, exactly.
TEST(PairTerms, ContinuityOfAUniformMotionIsZero) {
  const auto E = eos();
  std::vector<Neighbour> nb;
  for (int a = -2; a <= 2; ++a)
    for (int b = -2; b <= 2; ++b)
      if (a || b) nb.push_back({0.01 * a + 0.001 * b, 0.01 * b, 0.7, -0.4, 1000.0 + a, 0.1, 1});
  const Neighbour i{0.0, 0.0, 0.7, -0.4, 1000.0, 0.1, 1};
  const double o[2] = {i.x, i.y};
  const PairConsts pc = consts(0.1, 0.02, 0.0, 0.0, 0.0);
  const sph::CubicSpline<2, Real> kern(kH);
  EXPECT_EQ((densityRate<2, false, false>(kern, pc, buffer(nb, o, E), targetOf(i, o, E))), 0.0);
}

// Shepard (3)-(4): a field of one density is kept; the filter averages
// others (the result lies within the neighbours' range).
TEST(PairTerms, ShepardKeepsAUniformDensity) {
  const auto E = eos();
  std::vector<Neighbour> same, mixed;
  for (int a = -2; a <= 2; ++a)
    for (int b = -2; b <= 2; ++b) {
      same.push_back({0.01 * a, 0.01 * b, 0, 0, 1002.0, 0.1, 1});
      mixed.push_back({0.01 * a, 0.01 * b, 0, 0, 995.0 + 2 * (a + 2), 0.1, 1});
    }
  const Neighbour i{0.0, 0.0, 0, 0, 1002.0, 0.1, 1};
  const double o[2] = {i.x, i.y};
  const PairConsts pc = consts(0.1, 0.02, 0.0, 0.0, 0.0);
  const sph::WendlandC2<2, Real> kern(kH);
  EXPECT_NEAR(shepardDensity<2>(kern, pc, buffer(same, o, E), targetOf(i, o, E)), 1002.0,
              1e-6 * 1002.0);  // float sums of 25 terms
  const double r = shepardDensity<2>(kern, pc, buffer(mixed, o, E), targetOf(i, o, E));
  EXPECT_GT(r, 995.0);
  EXPECT_LT(r, 1003.0);
  EXPECT_NEAR(r, 999.0, 0.5);  // symmetric in a: the mean
}

// Density diffusion (Molteni-Colagrossi with Fourtakas' correction): zero
// between particles in hydrostatic balance, rho_j - rho_i = rho0/c0^2 rho0
// g (z_i - z_j) in the linearised EOS, and not zero for equal densities
// one above the other.
TEST(PairTerms, DensityDiffusionVanishesInHydrostaticBalance) {
  const double g = -9.81, dz = 0.009, dx = 0.004;
  const double kHydro = kRho0 / (kC0 * kC0);
  const PairConsts pc = consts(0.1, 0.02, 0.0, 0.1, g);
  const Real vFr = Real(0.5);  // any V_j F r^2 / (r^2 + eta^2)
  // j lies dz below i (x_i - x_j = (dx, dz)): denser by rho0/c0^2 (-g) dz.
  const Real rhoI = 1000, rhoJ = Real(1000 + kHydro * (-g) * dz);
  const Real balanced = diffusionTerm<2>(pc, rhoI, rhoJ, vFr, Real(dx), Real(dz), Real(0));
  const Real uniform = diffusionTerm<2>(pc, rhoI, rhoI, vFr, Real(dx), Real(dz), Real(0));
  EXPECT_NEAR(balanced, 0.0, 1e-4 * std::abs(uniform));  // float rounding of the density
  EXPECT_GT(std::abs(uniform), 1e-3);
}

// The batched reductions give each target's sums the bits of one at a
// time: laneSums8 against laneSum (and laneSums, four at once), over lanes
// of mixed signs and magnitudes, where another order of the adds would
// round differently; SumBatch keeps its slots' targets.
TEST(PairTerms, BatchedLaneSumsHaveTheBitsOfSingleOnes) {
  Lanes in[8];
  std::uint32_t state = 12345u;
  auto next = [&state] {  // a fixed LCG: the test is the same every run
    state = state * 1664525u + 1013904223u;
    return Real(int(state >> 8) - (1 << 23)) * Real(1e-6);
  };
  for (auto& a : in)
    for (int l = 0; l < kSimdPad; ++l) a.v[l] = next() * (l % 3 == 0 ? Real(1e4) : Real(1));
  Real out[8];
  laneSums8(in, out);
  bool someRoundingDiffers = false;
  for (int k = 0; k < 8; ++k) {
    EXPECT_EQ(out[k], laneSum(in[k])) << k;
    Real serial = 0;
    for (int l = 0; l < kSimdPad; ++l) serial += in[k].v[l];
    someRoundingDiffers = someRoundingDiffers || serial != out[k];
  }
  EXPECT_TRUE(someRoundingDiffers);  // the lanes do tell one order of adds from another
  Real four[4];
  laneSums(in[4], in[5], in[6], in[7], four);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(four[k], out[4 + k]) << k;

  SumBatch<2> batch;
  for (std::uint32_t i = 0; i < 3; ++i) {
    batch.add(10 + i);
    batch.lanes(0) = in[i];
    batch.lanes(1) = in[7 - i];
  }
  EXPECT_FALSE(batch.full());
  Real s[2][SumBatch<2>::kSize];
  batch.sums(s);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(batch.index[k], std::uint32_t(10 + k));
    EXPECT_EQ(s[0][k], out[k]);
    EXPECT_EQ(s[1][k], out[7 - k]);
  }
  for (int k = 3; k < SumBatch<2>::kSize; ++k) EXPECT_EQ(s[0][k], Real(0));  // unused slots
}

// fillBuffer against a plain copy: for cells across the grid (the last
// ones reach the end of the particle arrays, whose positions are not
// padded), each pass's fields, the positions relative to the origin, the
// padding (massless and far away) up to a multiple of kSimdPad.
template <int D>
void fillBufferCopiesTheStencil(unsigned seed) {
  std::uint32_t state = seed;
  auto next = [&state] {
    state = state * 1664525u + 1013904223u;
    return double(state >> 8) / double(1u << 24);
  };
  sph::Box dom;
  for (int d = 0; d < D; ++d) dom.min[d] = 0.0, dom.max[d] = 1.0;
  sph::Particles<D> P;
  for (int i = 0; i < 700; ++i) {
    std::array<double, D> pos;
    for (int d = 0; d < D; ++d) pos[d] = next();
    P.push(pos, 990.0 + 20.0 * next(), 0.1 + next(), static_cast<sph::Kind>(i % 4 == 0));
    for (int d = 0; d < D; ++d) P.v[d].back() = next() - 0.5;
  }
  sph::CellGrid<D> grid(dom, D == 2 ? 0.1 : 0.125);
  sph::detail::OrderingScratch scratch;
  ASSERT_TRUE(sph::detail::sortByCell(P, grid, scratch));
  const auto E = eos();
  Packed<D> K;
  K.pack(P, &E, 1);
  const auto& active = grid.activeCells();
  const BufferFields passes[] = {
      {}, {true, true, true, false}, {true, true, false, false}, {false, false, true, false}};
  NeighborBuffer<D> B;
  for (std::size_t a = 0; a < active.size(); a += 3) {
    const std::int64_t c0 = active[a];
    const std::int64_t c1 = a + 1 < active.size() && active[a + 1] == c0 + 1 ? c0 + 1 : c0;
    const auto origin = originOf(P, grid.cellStart(c0));
    std::vector<std::uint32_t> want;
    grid.forEachStencilRun(c0, c1, kReach<D>, [&](std::uint32_t b, std::uint32_t e) {
      for (std::uint32_t j = b; j < e; ++j) want.push_back(j);
    });
    for (const BufferFields& f : passes) {
      fillBuffer(B, grid, c0, c1, K, origin.data(), f);
      ASSERT_EQ(B.n, (want.size() + kSimdPad - 1) / kSimdPad * kSimdPad);
      for (std::size_t k = 0; k < want.size(); ++k) {
        const std::uint32_t j = want[k];
        for (int d = 0; d < D; ++d) {
          ASSERT_EQ(B.x[d][k], Real(P.x[d][j] - origin[d])) << "cell " << c0 << ", entry " << k;
          if (f.v) {
            ASSERT_EQ(B.v[d][k], K.v[d][j]);
          }
        }
        ASSERT_EQ(B.m[k], K.m[j]);
        if (f.fluid) {
          ASSERT_EQ(B.fluid[k], K.fluid[j]);
        }
        if (f.rho) {
          ASSERT_EQ(B.rho[k], K.rho[j]);
        }
        if (f.thermo) {
          ASSERT_EQ(B.prho2[k], K.prho2[j]);
          ASSERT_EQ(B.c[k], K.c[j]);
        }
      }
      for (std::size_t k = want.size(); k < B.n; ++k) {
        ASSERT_EQ(B.m[k], Real(0));
        for (int d = 0; d < D; ++d) ASSERT_EQ(B.x[d][k], kFar);
      }
    }
  }
}
TEST(PairTerms, FillBufferCopiesTheStencil2D) { fillBufferCopiesTheStencil<2>(7); }
TEST(PairTerms, FillBufferCopiesTheStencil3D) { fillBufferCopiesTheStencil<3>(8); }

}  // namespace
