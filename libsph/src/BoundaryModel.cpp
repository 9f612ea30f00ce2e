#include "BoundaryModel.hpp"

#include <cmath>
#include <sph/Kernel.hpp>
#include <utility>

#include "NeighborBuffers.hpp"

namespace sph::detail {

namespace {

template <int D>
class DynamicBoundary final : public BoundaryModel<D> {
 public:
  DynamicBoundary() : BoundaryModel<D>(BoundaryModel<D>::Sets::None) {}
  void beforeEvaluation(Particles<D>&, const CellGrid<D>&) override {}
};

/// Solves the N x N system A u = b in place by Gaussian elimination with
/// partial pivoting; returns the determinant of A (0 when singular, then u
/// is not set).
template <int N>
double solveSmall(double (&A)[N][N], double (&b)[N], double (&u)[N]) {
  double det = 1.0;
  for (int c = 0; c < N; ++c) {
    int piv = c;
    for (int r = c + 1; r < N; ++r)
      if (std::abs(A[r][c]) > std::abs(A[piv][c])) piv = r;
    if (A[piv][c] == 0.0) return 0.0;
    if (piv != c) {
      for (int k = 0; k < N; ++k) std::swap(A[c][k], A[piv][k]);
      std::swap(b[c], b[piv]);
      det = -det;
    }
    det *= A[c][c];
    for (int r = c + 1; r < N; ++r) {
      const double f = A[r][c] / A[c][c];
      for (int k = c; k < N; ++k) A[r][k] -= f * A[c][k];
      b[r] -= f * b[c];
    }
  }
  for (int r = N - 1; r >= 0; --r) {
    double s = b[r];
    for (int k = r + 1; k < N; ++k) s -= A[r][k] * u[k];
    u[r] = s / A[r][r];
  }
  return det;
}

/// Sets the density of each boundary particle that has a ghost offset from
/// the fluid around its ghost node, by the first-order consistent
/// (linear-exact) estimate of density and gradient there, extrapolated back
/// to the particle; the zeroth-order (Shepard) estimate where the moment
/// matrix is near singular (determinant < 1e-3), rho0 where no fluid is
/// within 2h of the ghost node.
template <int D>
class ModifiedBoundary final : public BoundaryModel<D> {
 public:
  ModifiedBoundary(KernelType kernel, double h, double rho0)
      : BoundaryModel<D>(BoundaryModel<D>::Sets::Ghosts), kernel_(kernel), h_(h), rho0_(rho0) {}

  void beforeEvaluation(Particles<D>& P, const CellGrid<D>& grid) override {
    dispatchKernel<D, double>(kernel_, h_, [&](const auto& kern) { run(P, grid, kern); });
  }

  std::size_t bytes() const override { return fluidBefore_.capacity() * sizeof(std::uint32_t); }

 private:
  template <class Kern>
  void run(Particles<D>& P, const CellGrid<D>& grid, const Kern& kern) {
    constexpr int N = D + 1;
    constexpr double kDetLimit = 1e-3;  // English et al. 2022; A is dimensionless
    const double rho0 = rho0_;
    const double supp = 2.0 * h_;
    const std::int64_t n = static_cast<std::int64_t>(P.size());
    // Fluid particles before index k (particles are sorted by cell): lets
    // the search skip rows of cells without fluid, most of them at dry walls.
    std::vector<std::uint32_t>& fluidBefore = fluidBefore_;
    countFluidBefore(P, fluidBefore);
#pragma omp parallel for schedule(dynamic, 256)
    for (std::int64_t ii = 0; ii < n; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      if (P.isFluid(i) || !P.hasGhost(i)) continue;  // no ghost: a dynamic boundary particle
      std::array<double, D> g;
      for (int d = 0; d < D; ++d) g[d] = P.x[d][i] + P.ghost[d][i];
      // With u = (rho_g, -grad rho_g) and dx = x_g - x_j, rho_j ~ rho_g -
      // grad rho_g . dx, so sum_j V_j rho_j (W, grad W) = A u with the
      // moment matrix A below and grad W = F dx.
      double A[N][N] = {}, b[N] = {}, u[N] = {};
      auto pair = [&](std::uint32_t j) {
        if (!P.isFluid(j)) return;
        double dx[D], r2 = 0.0;
        for (int d = 0; d < D; ++d) {
          dx[d] = g[d] - P.x[d][j];
          r2 += dx[d] * dx[d];
        }
        if (r2 >= supp * supp) return;
        const double r = std::sqrt(r2);
        const double w = kern.W(r), F = kern.F(r);
        const double m = P.mass[j], V = m / P.rho[j];
        double row0[N], rowW[N];
        row0[0] = w;
        rowW[0] = 1.0;
        for (int d = 0; d < D; ++d) {
          row0[1 + d] = F * dx[d];
          rowW[1 + d] = dx[d];
        }
        for (int a = 0; a < N; ++a) {
          b[a] += m * row0[a];
          for (int c = 0; c < N; ++c) A[a][c] += V * row0[a] * rowW[c];
        }
      };
      grid.forEachCandidateRun(g, supp, [&](std::uint32_t lo, std::uint32_t hi) {
        if (fluidBefore[hi] != fluidBefore[lo])
          for (std::uint32_t j = lo; j < hi; ++j) pair(j);
      });
      const double a00 = A[0][0], b0 = b[0];
      double rho = rho0;
      if (a00 > 0.0) {
        const double det = solveSmall<N>(A, b, u);
        if (std::abs(det) >= kDetLimit) {
          rho = u[0];  // rho_b = rho_g + grad rho_g . (x_b - x_g), x_b - x_g = -ghost
          for (int d = 0; d < D; ++d) rho += u[1 + d] * P.ghost[d][i];
        } else {
          rho = b0 / a00;
        }
      }
      P.rho[i] = rho;
    }
  }

  KernelType kernel_;
  double h_, rho0_;
  std::vector<std::uint32_t> fluidBefore_;
};

/// The generalized wall boundary of Adami, Hu & Adams (J. Comput. Phys. 231
/// (2012) 7057-7075, eq. 27): each boundary particle w takes the pressure
///   p_w = [sum_f p_f W_wf + (g - a_w) . sum_f rho_f (x_w - x_f) W_wf] / sum_f W_wf
/// over its fluid neighbours f within 2h, which makes the pressure
/// gradient across the wall the one the fluid's momentum balance asks for
/// (hydrostatic under gravity, -rho a_w . n on an accelerating face), so
/// the fluid stays one spacing from the boundary particles, i.e. on the
/// wall's face (they sit dp/2 behind it). p_w is floored at 0 (a wall does
/// not pull on the water, as the dynamic boundary's rho >= rho0), and the
/// particle's density is the EOS's for p_w (rho0 where no fluid is near).
/// a_w is the particle's acceleration, Particles::a (zero for fixed walls
/// and gates; a placed structure's from its velocity change over the step).
template <int D>
class GeneralizedBoundary final : public BoundaryModel<D> {
 public:
  GeneralizedBoundary(KernelType kernel, double h, const Murnaghan& eos,
                      const std::array<double, 3>& g)
      : BoundaryModel<D>(BoundaryModel<D>::Sets::All), kernel_(kernel), h_(h), eos_(eos) {
    for (int d = 0; d < D; ++d) g_[d] = g[d];
  }

  void beforeEvaluation(Particles<D>& P, const CellGrid<D>& grid) override {
    dispatchKernel<D, double>(kernel_, h_, [&](const auto& kern) { run(P, grid, kern); });
  }

  std::size_t bytes() const override {
    return fluidBefore_.capacity() * sizeof(std::uint32_t) + pf_.capacity() * sizeof(double);
  }

 private:
  template <class Kern>
  void run(Particles<D>& P, const CellGrid<D>& grid, const Kern& kern) {
    const double supp2 = 4.0 * h_ * h_;
    const double rho0 = eos_.rho0;
    const std::int64_t n = static_cast<std::int64_t>(P.size());
    std::vector<std::uint32_t>& fluidBefore = fluidBefore_;
    countFluidBefore(P, fluidBefore);
    std::vector<double>& pf = pf_;  // the fluid's pressures, once each
    pf.resize(P.size());
#pragma omp parallel
    {
#pragma omp for schedule(static)
      for (std::int64_t ii = 0; ii < n; ++ii) {
        const auto i = static_cast<std::size_t>(ii);
        pf[i] = P.isFluid(i) ? eos_.pressure(P.rho[i]) : 0.0;
      }
#pragma omp for schedule(dynamic, 256)
      for (std::int64_t ii = 0; ii < n; ++ii) {
        const auto i = static_cast<std::size_t>(ii);
        if (P.isFluid(i)) continue;
        std::array<double, D> xw;
        for (int d = 0; d < D; ++d) xw[d] = P.x[d][i];
        double sw = 0.0, sp = 0.0, sr[D] = {};
        auto pair = [&](std::uint32_t j) {
          if (!P.isFluid(j)) return;
          double dx[D], r2 = 0.0;
          for (int d = 0; d < D; ++d) {
            dx[d] = xw[d] - P.x[d][j];
            r2 += dx[d] * dx[d];
          }
          if (r2 >= supp2) return;
          const double w = kern.W(std::sqrt(r2));
          sw += w;
          sp += pf[j] * w;
          const double rw = P.rho[j] * w;
          for (int d = 0; d < D; ++d) sr[d] += rw * dx[d];
        };
        grid.forEachCandidateRun(xw, 2.0 * h_, [&](std::uint32_t lo, std::uint32_t hi) {
          if (fluidBefore[hi] != fluidBefore[lo])
            for (std::uint32_t j = lo; j < hi; ++j) pair(j);
        });
        double rho = rho0;
        if (sw > 0.0) {
          double p = sp;
          for (int d = 0; d < D; ++d) p += (g_[d] - P.a[d][i]) * sr[d];
          p /= sw;
          if (p > 0.0) rho = eos_.density(p);
        }
        P.rho[i] = rho;
      }
    }
  }

  KernelType kernel_;
  double h_;
  Murnaghan eos_;
  double g_[D] = {};
  std::vector<std::uint32_t> fluidBefore_;
  std::vector<double> pf_;
};

}  // namespace

template <int D>
std::unique_ptr<BoundaryModel<D>> BoundaryModel<D>::make(const CaseParams& params, double h,
                                                         const Murnaghan& eos) {
  if (params.numerics.boundary == BoundaryType::Modified)
    return std::make_unique<ModifiedBoundary<D>>(params.numerics.kernel, h, eos.rho0);
  if (params.numerics.boundary == BoundaryType::Generalized)
    return std::make_unique<GeneralizedBoundary<D>>(params.numerics.kernel, h, eos,
                                                    params.gravityVector());
  return std::make_unique<DynamicBoundary<D>>();
}

template class BoundaryModel<2>;
template class BoundaryModel<3>;

}  // namespace sph::detail
