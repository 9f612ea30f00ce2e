#pragma once
/// \file PairTerms.hpp
/// Internal to libsph: the pair terms of each equation over a neighbour
/// buffer, one function per pass: momentum (5) with the artificial
/// viscosity (6)-(7), the laminar viscosity and continuity (fluidRates),
/// the fluid's force on a structure particle (structureRates), continuity
/// with the density diffusion term (densityRate), the Shepard filter (3)-(4)
/// (shepardDensity).
#include <cmath>
#include <cstring>
#include <sph/Viscosity.hpp>

#include "NeighborBuffers.hpp"

// Internal linkage (an unnamed namespace; these headers serve PairPasses.cpp
// alone, and the unit tests): g++ then inlines the pair loops into the passes as it did when
// they lived in Simulation.cpp (with external linkage bench2d ran 12 %
// slower, with the same results).
namespace sph::detail {
namespace {  // NOLINT(google-build-namespaces)

/// Constants of the pair loops. The loops take them (and the kernel) by
/// value: through a reference g++ 12 keeps reloading them and gives up
/// vectorising.
struct PairConsts {
  Real h, eta2, supp2, q1, q2, visc2;  // visc2 = 2 x dynamic viscosity
  Real bvisc;                          // factor on Pi_ij of fluid-boundary pairs
  // Density diffusion: diff = 2 delta h c0; kH = rho0 / c0^2 turns the
  // hydrostatic pressure difference rho0 g . (x_j - x_i) into a density one.
  Real diff, kH, gx, gy, gz;
};

/// The target particle of a pair loop, in the loops' precision, its
/// position relative to the buffer's origin.
template <int D>
struct Target {
  Real x[3] = {0, 0, 0}, v[3] = {0, 0, 0};
  Real rho = 1, prho2 = 0, c = 0;
};

/// The terms of eq. (5) between a target and neighbour j of the buffer,
/// shared by the fluid and the structure loops: relative position and
/// velocity, m_j F_ij, the pressure sum p_i/rho_i^2 + p_j/rho_j^2, the
/// artificial viscosity Pi_ij (6)-(7), mu_ij, and the laminar coefficient
/// m_j F_ij 2 mu / (rho_i rho_j) r^2 / (r^2 + eta^2). Inlined into the loops.
struct PairTerms {
  Real dx, dy, dz, ux, uy, uz, vdx, mF, psum, pi, mu, lam;
  Real vFr;  ///< V_j F_ij r^2 / (r^2 + eta^2), V_j = m_j / rho_j
};

/// Raw pointers into a neighbour buffer, taken once per loop (through the
/// vectors g++ reloads them every iteration and the loop runs 3x slower).
template <int D>
struct BufferView {
  const Real *x, *y, *z, *vx, *vy, *vz, *rho, *prho2, *c, *m;
  explicit BufferView(const NeighborBuffer<D>& B)
      : x(B.x[0].data()),
        y(B.x[1].data()),
        z(B.x[D - 1].data()),
        vx(B.v[0].data()),
        vy(B.v[1].data()),
        vz(B.v[D - 1].data()),
        rho(B.rho.data()),
        prho2(B.prho2.data()),
        c(B.c.data()),
        m(B.m.data()) {}
};

/// The partial sums of a pair loop, one per SIMD lane: lane l sums the
/// neighbours j = l (mod kSimdPad). The loops below run over whole chunks
/// of kSimdPad neighbours (the buffers are padded to that), and laneSum()
/// adds the lanes pairwise, 16 -> 8 -> 4 -> 2 -> 1. With `omp simd
/// reduction` g++ 12 added the lanes one after the other in scalar code,
/// which took a quarter of bench2d's full evaluation (perf annotate).
struct alignas(64) Lanes {
  Real v[kSimdPad];
};
static_assert(kSimdPad == 16, "laneReduce() halves 16 lanes");
// g++'s vector extensions for the reductions: 16, 8 and 4 lanes.
using V16 = Real __attribute__((vector_size(16 * sizeof(Real))));
using V8 = Real __attribute__((vector_size(8 * sizeof(Real))));
using V4 = Real __attribute__((vector_size(4 * sizeof(Real))));
/// The operation laneReduce() combines the lanes with.
enum class LaneOp { Sum, Max, Min };
/// out = x op y, lane by lane (by reference: a vector passed by value to a
/// function changes the ABI without AVX, which g++ warns about).
template <LaneOp Op, class V>
inline void combine(const V& x, const V& y, V& out) {
  if constexpr (Op == LaneOp::Sum)
    out = x + y;
  else if constexpr (Op == LaneOp::Max)
    out = y > x ? y : x;
  else
    out = y < x ? y : x;
}
/// The pairwise combination of the 16 lanes with Op (l with l + 8, then
/// with l + 4, l + 2, l + 1), in registers: g++'s vector extensions, which
/// it lowers to the variant's vector width. (Through memory, each half
/// read back from a whole-vector store, it stalled on store forwarding.)
template <LaneOp Op>
inline Real laneReduce(const Lanes& a) {
  V16 v;
  std::memcpy(&v, a.v, sizeof v);
  const V8 lo8 = __builtin_shufflevector(v, v, 0, 1, 2, 3, 4, 5, 6, 7);
  const V8 hi8 = __builtin_shufflevector(v, v, 8, 9, 10, 11, 12, 13, 14, 15);
  V8 s8;
  combine<Op>(lo8, hi8, s8);
  const V4 lo4 = __builtin_shufflevector(s8, s8, 0, 1, 2, 3);
  const V4 hi4 = __builtin_shufflevector(s8, s8, 4, 5, 6, 7);
  V4 s4;
  combine<Op>(lo4, hi4, s4);
  Real s0, s1, s;
  combine<Op>(s4[0], s4[2], s0);
  combine<Op>(s4[1], s4[3], s1);
  combine<Op>(s0, s1, s);
  return s;
}
/// laneSum() of four Lanes at once, into out[0..3], bit for bit the same:
/// the same pairings, with the four halves packed into whole vectors at
/// each level (a third of the shuffles and adds of four laneSum()s).
inline void laneSums(const Lanes& a, const Lanes& b, const Lanes& c, const Lanes& d, Real* out) {
  V16 v[4];
  std::memcpy(&v[0], a.v, sizeof(V16));
  std::memcpy(&v[1], b.v, sizeof(V16));
  std::memcpy(&v[2], c.v, sizeof(V16));
  std::memcpy(&v[3], d.v, sizeof(V16));
  V8 h[4];  // lane l + lane l + 8
  for (int k = 0; k < 4; ++k)
    h[k] = __builtin_shufflevector(v[k], v[k], 0, 1, 2, 3, 4, 5, 6, 7) +
           __builtin_shufflevector(v[k], v[k], 8, 9, 10, 11, 12, 13, 14, 15);
  const V16 ab =
      __builtin_shufflevector(h[0], h[1], 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const V16 cd =
      __builtin_shufflevector(h[2], h[3], 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  // l + l + 4 within each: [a b] and [c d], 4 lanes each
  const V8 ab4 = __builtin_shufflevector(ab, ab, 0, 1, 2, 3, 8, 9, 10, 11) +
                 __builtin_shufflevector(ab, ab, 4, 5, 6, 7, 12, 13, 14, 15);
  const V8 cd4 = __builtin_shufflevector(cd, cd, 0, 1, 2, 3, 8, 9, 10, 11) +
                 __builtin_shufflevector(cd, cd, 4, 5, 6, 7, 12, 13, 14, 15);
  const V16 q =
      __builtin_shufflevector(ab4, cd4, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  // (0 + 2, 1 + 3) of each four, then their sum
  const V8 p2 = __builtin_shufflevector(q, q, 0, 1, 4, 5, 8, 9, 12, 13) +
                __builtin_shufflevector(q, q, 2, 3, 6, 7, 10, 11, 14, 15);
  const V4 p1 =
      __builtin_shufflevector(p2, p2, 0, 2, 4, 6) + __builtin_shufflevector(p2, p2, 1, 3, 5, 7);
  for (int k = 0; k < 4; ++k) out[k] = p1[k];
}
/// laneSum() of eight Lanes at once, out[k] = laneSum(in[k]) bit for bit:
/// the same pairings, two targets' halves packed into one vector at the
/// first level, four at the second, eight at the third. 16 shuffles and 8
/// adds for eight sums, where laneSums() takes about as many for four and
/// eight one after the other wait on each other (the reductions after each
/// target's loop were 10 % of bench2d's run in perf; the full evaluation
/// batches its fluid targets' lanes: SumBatch. The continuity pass, one sum
/// per target, did not gain from it.)
inline void laneSums8(const Lanes* in, Real* out) {
  V16 v[8];
  for (int k = 0; k < 8; ++k) std::memcpy(&v[k], in[k].v, sizeof(V16));
  V16 a[4];  // [h_2k, h_2k+1], h(l) = lane l + lane l + 8, l < 8
  for (int k = 0; k < 4; ++k)
    a[k] = __builtin_shufflevector(v[2 * k], v[2 * k + 1], 0, 1, 2, 3, 4, 5, 6, 7, 16, 17, 18, 19,
                                   20, 21, 22, 23) +
           __builtin_shufflevector(v[2 * k], v[2 * k + 1], 8, 9, 10, 11, 12, 13, 14, 15, 24, 25, 26,
                                   27, 28, 29, 30, 31);
  V16 b[2];  // [q_4k .. q_4k+3], q(l) = h(l) + h(l + 4), l < 4
  for (int k = 0; k < 2; ++k)
    b[k] = __builtin_shufflevector(a[2 * k], a[2 * k + 1], 0, 1, 2, 3, 8, 9, 10, 11, 16, 17, 18, 19,
                                   24, 25, 26, 27) +
           __builtin_shufflevector(a[2 * k], a[2 * k + 1], 4, 5, 6, 7, 12, 13, 14, 15, 20, 21, 22,
                                   23, 28, 29, 30, 31);
  // [p_0 .. p_7], p(l) = q(l) + q(l + 2), l < 2; then p(0) + p(1)
  const V16 c = __builtin_shufflevector(b[0], b[1], 0, 1, 4, 5, 8, 9, 12, 13, 16, 17, 20, 21, 24,
                                        25, 28, 29) +
                __builtin_shufflevector(b[0], b[1], 2, 3, 6, 7, 10, 11, 14, 15, 18, 19, 22, 23, 26,
                                        27, 30, 31);
  const V8 d = __builtin_shufflevector(c, c, 0, 2, 4, 6, 8, 10, 12, 14) +
               __builtin_shufflevector(c, c, 1, 3, 5, 7, 9, 11, 13, 15);
  for (int k = 0; k < 8; ++k) out[k] = d[k];
}

/// The lanes of up to kSize targets' sums, Q per target, gathered so that
/// laneSums8() reduces them together: a pass adds a target (add()), writes
/// its lanes into lanes(q), and when the batch is full (or its targets are
/// done) sums() gives each target's Q sums, the bits of laneSum().
template <int Q>
struct SumBatch {
  static constexpr int kSize = 8;
  Lanes q[Q][kSize] = {};  // zero: the unused slots of a partial batch sum zero
  std::uint32_t index[kSize] = {};
  int n = 0;
  bool full() const { return n == kSize; }
  /// A slot for target i; its lanes are then lanes(q) for each q < Q.
  void add(std::uint32_t i) { index[n++] = i; }
  Lanes& lanes(int k) { return q[k][n - 1]; }
  /// out[k][s] = laneSum of quantity k of slot s, for s < n.
  void sums(Real (&out)[Q][kSize]) const {
    for (int k = 0; k < Q; ++k) laneSums8(q[k], out[k]);
  }
};

inline Real laneSum(const Lanes& a) { return laneReduce<LaneOp::Sum>(a); }
inline Real laneMax(const Lanes& a) { return laneReduce<LaneOp::Max>(a); }
inline Real laneMin(const Lanes& a) { return laneReduce<LaneOp::Min>(a); }
/// A Lanes with every lane `x`.
inline Lanes lanesOf(Real x) {
  Lanes a;
  for (int l = 0; l < kSimdPad; ++l) a.v[l] = x;
  return a;
}

template <int D, class K>
inline PairTerms pairTerms(const K& kern, const PairConsts& pc, const BufferView<D>& b,
                           const Target<D>& ti, Real visc_i, std::size_t j) {
  PairTerms t;
  t.dx = ti.x[0] - b.x[j];
  t.dy = ti.x[1] - b.y[j];
  t.dz = D == 3 ? ti.x[2] - b.z[j] : Real(0);
  const Real r2 = t.dx * t.dx + t.dy * t.dy + t.dz * t.dz;
  const Real F = r2 < pc.supp2 ? kern.F(std::sqrt(r2)) : Real(0);
  t.ux = ti.v[0] - b.vx[j];
  t.uy = ti.v[1] - b.vy[j];
  t.uz = D == 3 ? ti.v[2] - b.vz[j] : Real(0);
  t.vdx = t.ux * t.dx + t.uy * t.dy + t.uz * t.dz;
  // The pair's three quotients, 1 / (r^2 + eta^2) (the laminar term and
  // mu_ij), 1 / rho_j (V_j) and 1 / rhobar_ij (Pi_ij), from one division
  // (three divisions ran bench2d's full evaluation 7 % slower on one
  // thread). The product stays far inside float's range: r^2 < 3e30 even
  // for the padding (kFar), and densities are O(1e3).
  const Real d1 = r2 + pc.eta2, rj = b.rho[j], rs = ti.rho + rj, rr = rj * rs;
  const Real inv = Real(1) / (d1 * rr), invd = inv * d1;
  const Real invD1 = inv * rr;       // 1 / (r^2 + eta^2)
  const Real invRhoJ = invd * rs;    // 1 / rho_j
  const Real invRhoSum = invd * rj;  // 1 / (rho_i + rho_j) = 1 / (2 rhobar)
  t.mu = pc.h * t.vdx * invD1;       // eq. (7), eta^2 = 0.01 h^2
  // Pi_ij with cbar = (c_i + c_j) / 2 and 1 / rhobar = 2 / (rho_i + rho_j):
  // the factors 1/2 and 2 cancel but on q1's term, exactly (powers of two),
  // for two multiplications fewer.
  t.pi = avPiOver(pc.q1 + pc.q1, pc.q2, t.mu, t.vdx, ti.c + b.c[j], invRhoSum);
  t.mF = b.m[j] * F;
  t.psum = ti.prho2 + b.prho2[j];
  t.vFr = t.mF * invRhoJ * r2 * invD1;
  t.lam = t.vFr * visc_i;
  return t;
}

/// The density diffusion term of pair ij: for psi_ij = 2 (rho_j - rho_i -
/// rho^H_ji) x_ji / (r^2 + eta^2), delta h c0 psi_ij . grad_i W_ij V_j =
/// -2 delta h c0 (rho_j - rho_i - rho^H_ji) V_j F r^2 / (r^2 + eta^2), with
/// rho^H_ji = rho0 g . x_ji / c0^2 (the linearised EOS) and x_ji = -(dx, dy,
/// dz). Zero in a fluid at rest in hydrostatic balance; antisymmetric in ij,
/// so sum_i V_i D_i = 0.
template <int D>
inline Real diffusionTerm(const PairConsts& pc, Real rho_i, Real rho_j, Real vFr, Real dx, Real dy,
                          Real dz) {
  const Real gd = pc.gx * dx + pc.gy * dy + (D == 3 ? pc.gz * dz : Real(0));
  return -pc.diff * (rho_j - rho_i + pc.kH * gd) * vFr;
}

/// Momentum (5) with artificial viscosity (6)-(7), laminar viscosity
/// (Morris et al. 1997; Laminar false when the viscosity is zero, which
/// leaves out its terms) and continuity for one fluid particle over the
/// buffer, as lanes (Lanes): *acc[d] of the acceleration's component d
/// (less gravity), dr of the continuity rate; `mm` keeps each lane's max
/// |mu_ij| (for the time-step limit) over this and earlier targets.
template <int D, bool Diffuse, bool Laminar, class K>
void fluidLanes(const K kern, const PairConsts pc, const NeighborBuffer<D>& B, const Target<D> ti,
                Lanes* const* acc, Lanes& odr, Lanes& omm) {
  const Real visc_i = pc.visc2 / ti.rho;
  const BufferView<D> b(B);
  const Real* bf = B.fluid.data();
  const Real bvisc1 = pc.bvisc - Real(1);
  Lanes ax{}, ay{}, az{}, dr{}, mm = omm;  // locals: the outputs might alias the buffer
  const std::size_t n = B.n;
  for (std::size_t j0 = 0; j0 < n; j0 += kSimdPad) {
#pragma omp simd
    for (int l = 0; l < kSimdPad; ++l) {
      const std::size_t j = j0 + std::size_t(l);
      const PairTerms t = pairTerms<D>(kern, pc, b, ti, visc_i, j);
      // Pi_ij times 1 for a fluid neighbour (bf = 1), boundary_viscosity otherwise.
      const Real pi = t.pi * (pc.bvisc - bvisc1 * bf[j]);
      const Real s = t.mF * (t.psum + pi);
      Real d = t.mF * t.vdx;
      if constexpr (Diffuse)  // fluid neighbours only (bf = 1)
        d += bf[j] * diffusionTerm<D>(pc, ti.rho, b.rho[j], t.vFr, t.dx, t.dy, t.dz);
      dr.v[l] += d;
      if constexpr (Laminar) {
        ax.v[l] += t.lam * t.ux - s * t.dx;
        ay.v[l] += t.lam * t.uy - s * t.dy;
        if constexpr (D == 3) az.v[l] += t.lam * t.uz - s * t.dz;
      } else {
        ax.v[l] -= s * t.dx;
        ay.v[l] -= s * t.dy;
        if constexpr (D == 3) az.v[l] -= s * t.dz;
      }
      const Real amu = t.mF != Real(0) ? std::abs(t.mu) : Real(0);
      mm.v[l] = amu > mm.v[l] ? amu : mm.v[l];
    }
  }
  *acc[0] = ax;
  *acc[1] = ay;
  if constexpr (D == 3) *acc[2] = az;
  odr = dr;
  omm = mm;
}

/// fluidLanes() for one target, its sums reduced: the acceleration (less
/// gravity), the continuity rate, and the max |mu_ij| for the time-step
/// limit. (The passes batch their targets' reductions instead.)
template <int D, bool Diffuse, bool Laminar, class K>
Real fluidRates(const K kern, const PairConsts pc, const NeighborBuffer<D>& B, const Target<D> ti,
                double* acc, double& drho) {
  Lanes ax, ay, az{}, dr, mm{};
  Lanes* const a[3] = {&ax, &ay, &az};
  fluidLanes<D, Diffuse, Laminar>(kern, pc, B, ti, a, dr, mm);
  Real sums[4];
  laneSums(ax, ay, az, dr, sums);  // az is zero in 2D
  acc[0] = sums[0];
  acc[1] = sums[1];
  if constexpr (D == 3) acc[2] = sums[2];
  drho = sums[3];
  return laneMax(mm);
}

/// For a structure particle s: the pair terms of eq. (5) with its fluid
/// neighbours only, split into pressure and viscous (artificial + laminar)
/// parts; m_s times them is the fluid's force on s. Also its continuity
/// rate from the fluid.
template <int D, class K>
void structureRates(const K kern, const PairConsts pc, const NeighborBuffer<D>& B,
                    const Target<D> ti, double* accP, double* accV, double& drho, Real& gap2) {
  const Real visc_i = pc.visc2 / ti.rho;
  const BufferView<D> b(B);
  const Real* bf = B.fluid.data();
  const Real bvisc = pc.bvisc;  // every pair here is fluid-boundary
  Lanes px{}, py{}, pz{}, qx{}, qy{}, qz{}, dr{}, g2 = lanesOf(kFar);
  const std::size_t n = B.n;
  for (std::size_t j0 = 0; j0 < n; j0 += kSimdPad) {
#pragma omp simd
    for (int l = 0; l < kSimdPad; ++l) {
      const std::size_t j = j0 + std::size_t(l);
      const PairTerms t = pairTerms<D>(kern, pc, b, ti, visc_i, j);
      const Real f = bf[j];  // 1 for fluid neighbours, 0 otherwise: exact masking
      const Real r2 = f != Real(0) ? t.dx * t.dx + t.dy * t.dy + t.dz * t.dz : kFar;
      g2.v[l] = r2 < g2.v[l] ? r2 : g2.v[l];
      const Real mF = t.mF * f;
      const Real sp = mF * t.psum;
      const Real sv = mF * t.pi * bvisc;
      const Real lam = t.lam * f;
      dr.v[l] += mF * t.vdx;
      px.v[l] -= sp * t.dx;
      py.v[l] -= sp * t.dy;
      qx.v[l] += lam * t.ux - sv * t.dx;
      qy.v[l] += lam * t.uy - sv * t.dy;
      if constexpr (D == 3) {
        pz.v[l] -= sp * t.dz;
        qz.v[l] += lam * t.uz - sv * t.dz;
      }
    }
  }
  accP[0] = laneSum(px);
  accP[1] = laneSum(py);
  accV[0] = laneSum(qx);
  accV[1] = laneSum(qy);
  if constexpr (D == 3) {
    accP[2] = laneSum(pz);
    accV[2] = laneSum(qz);
  }
  drho = laneSum(dr);
  gap2 = laneMin(g2);
}

/// Continuity, drho_i/dt = sum_j m_j (v_i - v_j) . grad W_ij; a boundary
/// particle (FluidOnly) sums over fluid neighbours only, and with Gap sets
/// `gap2` to the squared distance of the nearest one (the full evaluation's
/// penetration check; the continuity-only pass does not need it).
template <int D, bool FluidOnly, bool Diffuse, bool Gap = false, class K>
double densityRate(const K kern, const PairConsts pc, const NeighborBuffer<D>& B,
                   const Target<D> ti, Real* gap2 = nullptr) {
  static_assert(FluidOnly || !Gap, "the gap is a boundary particle's");
  static_assert(!(FluidOnly && Diffuse), "boundary particles take no density diffusion");
  const Real* bx = B.x[0].data();
  const Real* by = B.x[1].data();
  const Real* bz = D == 3 ? B.x[2].data() : nullptr;
  const Real* bvx = B.v[0].data();
  const Real* bvy = B.v[1].data();
  const Real* bvz = D == 3 ? B.v[2].data() : nullptr;
  const Real* bm = B.m.data();
  const Real* bf = B.fluid.data();
  const Real* brho = B.rho.data();
  const Real x0 = ti.x[0], x1 = ti.x[1], x2 = ti.x[2];
  const Real v0 = ti.v[0], v1 = ti.v[1], v2 = ti.v[2];
  Lanes dr{}, g2 = lanesOf(kFar);
  const std::size_t n = B.n;
  for (std::size_t j0 = 0; j0 < n; j0 += kSimdPad) {
#pragma omp simd
    for (int l = 0; l < kSimdPad; ++l) {
      const std::size_t j = j0 + std::size_t(l);
      const Real dx = x0 - bx[j];
      const Real dy = x1 - by[j];
      const Real dz = D == 3 ? x2 - bz[j] : Real(0);
      const Real r2 = dx * dx + dy * dy + dz * dz;
      if constexpr (Gap) {
        const Real rf = bf[j] != Real(0) ? r2 : kFar;
        g2.v[l] = rf < g2.v[l] ? rf : g2.v[l];
      }
      const Real r = std::sqrt(r2);
      const Real F = r2 < pc.supp2 ? kern.F(r) : Real(0);
      const Real vdx =
          (v0 - bvx[j]) * dx + (v1 - bvy[j]) * dy + (D == 3 ? (v2 - bvz[j]) * dz : Real(0));
      Real d = (FluidOnly ? bm[j] * bf[j] : bm[j]) * F * vdx;
      if constexpr (Diffuse) {
        const Real vFr = bm[j] * F * r2 / (brho[j] * (r2 + pc.eta2));  // one division
        d += bf[j] * diffusionTerm<D>(pc, ti.rho, brho[j], vFr, dx, dy, dz);
      }
      dr.v[l] += d;
    }
  }
  if constexpr (Gap) *gap2 = laneMin(g2);
  return laneSum(dr);
}

/// Shepard filter, eqs. (3)-(4): rho_i = sum m_j W_ij / sum (m_j / rho_j) W_ij.
template <int D, class K>
double shepardDensity(const K kern, const PairConsts pc, const NeighborBuffer<D>& B,
                      const Target<D> ti) {
  const Real* bx = B.x[0].data();
  const Real* by = B.x[1].data();
  const Real* bz = D == 3 ? B.x[2].data() : nullptr;
  const Real* bm = B.m.data();
  const Real* brho = B.rho.data();
  const Real x0 = ti.x[0], x1 = ti.x[1], x2 = ti.x[2];
  Lanes num{}, den{};
  const std::size_t n = B.n;
  for (std::size_t j0 = 0; j0 < n; j0 += kSimdPad) {
#pragma omp simd
    for (int l = 0; l < kSimdPad; ++l) {
      const std::size_t j = j0 + std::size_t(l);
      const Real dx = x0 - bx[j];
      const Real dy = x1 - by[j];
      const Real dz = D == 3 ? x2 - bz[j] : Real(0);
      const Real r2 = dx * dx + dy * dy + dz * dz;
      const Real w = r2 < pc.supp2 ? kern.W(std::sqrt(r2)) : Real(0);
      num.v[l] += bm[j] * w;
      den.v[l] += bm[j] / brho[j] * w;
    }
  }
  return double(laneSum(num)) / double(laneSum(den));
}

template <int D>
Target<D> target(const Particles<D>& P, const Packed<D>& K, std::uint32_t i, const double* origin) {
  Target<D> t;
  for (int d = 0; d < D; ++d) {
    t.x[d] = Real(P.x[d][i] - origin[d]);
    t.v[d] = K.v[d][i];
  }
  t.rho = K.rho[i];
  t.prho2 = K.prho2[i];
  t.c = K.c[i];
  return t;
}

}  // namespace
}  // namespace sph::detail
