#pragma once
/// \file PairTerms.hpp
/// Internal to libsph: the pair terms of each equation over a neighbour
/// buffer, one function per pass: momentum (5) with the artificial
/// viscosity (6)-(7), the laminar viscosity and continuity (fluidRates),
/// the fluid's force on a structure particle (structureRates), continuity
/// with the density diffusion term (densityRate), the Shepard filter (3)-(4)
/// (shepardDensity).
#include <cmath>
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
  const Real d1 = r2 + pc.eta2, rj = b.rho[j], rs = ti.rho + rj;
  const Real inv = Real(1) / (d1 * rj * rs);
  const Real invD1 = inv * rj * rs;                // 1 / (r^2 + eta^2)
  const Real invRhoJ = inv * d1 * rs;              // 1 / rho_j
  const Real invRhoBar = Real(2) * inv * d1 * rj;  // 1 / rhobar, rhobar = (rho_i + rho_j) / 2
  t.mu = pc.h * t.vdx * invD1;                     // eq. (7), eta^2 = 0.01 h^2
  t.pi = avPiOver(pc.q1, pc.q2, t.mu, t.vdx, Real(0.5) * (ti.c + b.c[j]), invRhoBar);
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
/// (Morris et al. 1997) and continuity for one fluid particle over the
/// buffer. Returns the max |mu_ij| for the time-step limit.
template <int D, bool Diffuse, class K>
Real fluidRates(const K kern, const PairConsts pc, const NeighborBuffer<D>& B, const Target<D> ti,
                double* acc, double& drho) {
  const Real visc_i = pc.visc2 / ti.rho;
  const BufferView<D> b(B);
  const Real* bf = B.fluid.data();
  const Real bvisc1 = pc.bvisc - Real(1);
  Real ax = 0, ay = 0, az = 0, dr = 0, mm = 0;
  const std::size_t n = B.n;
#pragma omp simd reduction(+ : ax, ay, az, dr) reduction(max : mm)
  for (std::size_t j = 0; j < n; ++j) {
    const PairTerms t = pairTerms<D>(kern, pc, b, ti, visc_i, j);
    // Pi_ij times 1 for a fluid neighbour (bf = 1), boundary_viscosity otherwise.
    const Real pi = t.pi * (pc.bvisc - bvisc1 * bf[j]);
    const Real s = t.mF * (t.psum + pi);
    dr += t.mF * t.vdx;
    if constexpr (Diffuse)  // fluid neighbours only (bf = 1)
      dr += bf[j] * diffusionTerm<D>(pc, ti.rho, b.rho[j], t.vFr, t.dx, t.dy, t.dz);
    ax += t.lam * t.ux - s * t.dx;
    ay += t.lam * t.uy - s * t.dy;
    az += t.lam * t.uz - s * t.dz;
    const Real amu = t.mF != Real(0) ? std::abs(t.mu) : Real(0);
    mm = amu > mm ? amu : mm;
  }
  acc[0] = ax;
  acc[1] = ay;
  if constexpr (D == 3) acc[2] = az;
  drho = dr;
  return mm;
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
  Real px = 0, py = 0, pz = 0, qx = 0, qy = 0, qz = 0, dr = 0, g2 = kFar;
  const std::size_t n = B.n;
#pragma omp simd reduction(+ : px, py, pz, qx, qy, qz, dr) reduction(min : g2)
  for (std::size_t j = 0; j < n; ++j) {
    const PairTerms t = pairTerms<D>(kern, pc, b, ti, visc_i, j);
    const Real f = bf[j];  // 1 for fluid neighbours, 0 otherwise: exact masking
    const Real r2 = f != Real(0) ? t.dx * t.dx + t.dy * t.dy + t.dz * t.dz : kFar;
    g2 = r2 < g2 ? r2 : g2;
    const Real mF = t.mF * f;
    const Real sp = mF * t.psum;
    const Real sv = mF * t.pi * bvisc;
    const Real lam = t.lam * f;
    dr += mF * t.vdx;
    px -= sp * t.dx;
    py -= sp * t.dy;
    pz -= sp * t.dz;
    qx += lam * t.ux - sv * t.dx;
    qy += lam * t.uy - sv * t.dy;
    qz += lam * t.uz - sv * t.dz;
  }
  accP[0] = px;
  accP[1] = py;
  accV[0] = qx;
  accV[1] = qy;
  if constexpr (D == 3) {
    accP[2] = pz;
    accV[2] = qz;
  }
  drho = dr;
  gap2 = g2;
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
  Real dr = 0, g2 = kFar;
  const std::size_t n = B.n;
#pragma omp simd reduction(+ : dr) reduction(min : g2)
  for (std::size_t j = 0; j < n; ++j) {
    const Real dx = x0 - bx[j];
    const Real dy = x1 - by[j];
    const Real dz = D == 3 ? x2 - bz[j] : Real(0);
    const Real r2 = dx * dx + dy * dy + dz * dz;
    if constexpr (Gap) {
      const Real rf = bf[j] != Real(0) ? r2 : kFar;
      g2 = rf < g2 ? rf : g2;
    }
    const Real r = std::sqrt(r2);
    const Real F = r2 < pc.supp2 ? kern.F(r) : Real(0);
    const Real vdx =
        (v0 - bvx[j]) * dx + (v1 - bvy[j]) * dy + (D == 3 ? (v2 - bvz[j]) * dz : Real(0));
    dr += (FluidOnly ? bm[j] * bf[j] : bm[j]) * F * vdx;
    if constexpr (Diffuse) {
      const Real vFr = bm[j] * F * r2 / (brho[j] * (r2 + pc.eta2));  // one division
      dr += bf[j] * diffusionTerm<D>(pc, ti.rho, brho[j], vFr, dx, dy, dz);
    }
  }
  if constexpr (Gap) *gap2 = g2;
  return dr;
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
  Real num = 0, den = 0;
  const std::size_t n = B.n;
#pragma omp simd reduction(+ : num, den)
  for (std::size_t j = 0; j < n; ++j) {
    const Real dx = x0 - bx[j];
    const Real dy = x1 - by[j];
    const Real dz = D == 3 ? x2 - bz[j] : Real(0);
    const Real r2 = dx * dx + dy * dy + dz * dz;
    const Real w = r2 < pc.supp2 ? kern.W(std::sqrt(r2)) : Real(0);
    num += bm[j] * w;
    den += bm[j] / brho[j] * w;
  }
  return double(num) / double(den);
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
