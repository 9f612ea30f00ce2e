#pragma once
/// \file NeighborBuffers.hpp
/// Internal to libsph: the data the pair loops read. Particles sorted by
/// cell are packed once per pass (Packed), each target cell's stencil is
/// copied into a contiguous, padded buffer (NeighborBuffer, fillBuffer),
/// and the groups of cells are split among the threads (cellGroups,
/// forEachGroup).
#include <omp.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <sph/Eos.hpp>
#include <sph/Kernel.hpp>
#include <sph/NeighborGrid.hpp>
#include <sph/Params.hpp>
#include <sph/Particles.hpp>
#include <vector>

#include "PairPasses.hpp"  // kReach

// Internal linkage (an unnamed namespace; these headers serve PairPasses.cpp
// alone, and the unit tests): g++ then inlines the pair loops into the passes as it did when
// they lived in Simulation.cpp (with external linkage bench2d ran 12 %
// slower, with the same results).
namespace sph::detail {
namespace {  // NOLINT(google-build-namespaces)

// The pair loops run in single precision: 16 lanes per AVX-512 vector and
// half the bytes per neighbour. Positions enter them relative to the target
// cell (a float keeps ~1e-7 of h there), and every sum over neighbours is
// converted back to double; the state (positions, velocities, densities)
// and the time integration stay in double.
using Real = float;

inline constexpr int kSimdPad = 16;  // buffers are padded to a multiple of this
inline constexpr Real kFar = 1e15f;  // relative position of padding entries: never a neighbour

/// Neighbour data of one target cell's stencil, copied once into contiguous
/// arrays so that each target particle runs one long vectorised loop.
/// Cache-line aligned: the buffers of two threads must not share a line.
template <int D>
struct alignas(64) NeighborBuffer {
  std::array<std::vector<Real>, D> x, v;
  std::vector<Real> rho, prho2, c, m, fluid;
  std::size_t n = 0;

  void ensure(std::size_t cap) {
    if (rho.size() >= cap) return;
    cap = cap + cap / 2 + kSimdPad;
    for (int d = 0; d < D; ++d) {
      x[d].resize(cap);
      v[d].resize(cap);
    }
    for (auto* f : {&rho, &prho2, &c, &m, &fluid}) f->resize(cap);
  }
  std::size_t bytes() const { return (2 * D + 5) * rho.capacity() * sizeof(Real); }
};

/// out[k] = number of fluid particles among 0..k-1 (particles sorted by
/// cell, so a run of indices is a run of cells): a prefix sum over the
/// threads' static blocks.
template <int D>
void countFluidBefore(const Particles<D>& P, std::vector<std::uint32_t>& out) {
  const std::size_t n = P.size();
  out.resize(n + 1);
  out[0] = 0;
  std::vector<std::uint32_t> blockSum;
#pragma omp parallel
  {
    const std::size_t nt = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t lo = n * t / nt, hi = n * (t + 1) / nt;
#pragma omp single
    blockSum.assign(nt + 1, 0u);
    std::uint32_t sum = 0;
    for (std::size_t k = lo; k < hi; ++k) out[k + 1] = sum += (P.isFluid(k) ? 1u : 0u);
    blockSum[t + 1] = sum;
#pragma omp barrier
#pragma omp single
    for (std::size_t k = 0; k < nt; ++k) blockSum[k + 1] += blockSum[k];
    const std::uint32_t before = blockSum[t];
    if (before)
      for (std::size_t k = lo; k < hi; ++k) out[k + 1] += before;
  }
}

/// The fields the pair loops read, copied in sorted order into arrays
/// padded by kSimdPad entries, so that the buffer fill may copy whole
/// chunks past the end of a run; the positions are read from the particles
/// themselves. Mass, kind and fluidBefore change only with the particles'
/// order: pack() copies them when `layout` differs from the last pack's.
template <int D>
struct Packed {
  std::array<const double*, D> x{};  ///< the particles' positions (P.x[d].data())
  std::size_t n = 0;                 ///< particles
  std::array<std::vector<Real>, D> v;
  std::vector<Real> rho, prho2, c, m, fluid;
  /// fluidBefore[i]: number of fluid particles among 0..i-1 (sorted order).
  std::vector<std::uint32_t> fluidBefore;
  std::uint64_t layout = ~std::uint64_t(0);

  /// With `eos`, also p / rho^2 and the sound speed (the full evaluation
  /// reads them; the other passes do not).
  void pack(const Particles<D>& P, const Murnaghan* eos, std::uint64_t order) {
    n = P.size();
    const std::size_t size = n + kSimdPad;
    for (int d = 0; d < D; ++d) x[d] = P.x[d].data();
    const bool full = order != layout || rho.size() != size;
    if (full) {
      for (int d = 0; d < D; ++d) v[d].resize(size);
      for (auto* f : {&rho, &prho2, &c, &m, &fluid}) f->resize(size);
    }
    // Raw pointers and one simple loop per job, so that g++ vectorises
    // them (through the vectors and with the EOS's branch inside, the loop
    // ran scalar: 7 ns per particle for bench2d's two packs a step).
    const std::int32_t fluidKind = static_cast<std::int32_t>(Kind::Fluid);
    const std::size_t count = n;
    const double* __restrict prho = P.rho.data();
    Real* __restrict qrho = rho.data();
    const Murnaghan e = eos ? *eos : Murnaghan{};
    const double c0 = e.c0();
    const bool seven = e.gamma == 7.0;
#pragma omp parallel
    {
      for (int d = 0; d < D; ++d) {
        const double* __restrict pv = P.v[d].data();
        Real* __restrict qv = v[d].data();
#pragma omp for simd schedule(static) nowait
        for (std::size_t i = 0; i < count; ++i) qv[i] = Real(pv[i]);
      }
      if (eos && seven) {
        Real* __restrict qp = prho2.data();
        Real* __restrict qc = c.data();
#pragma omp for simd schedule(static) nowait
        for (std::size_t i = 0; i < count; ++i) {
          const double r = prho[i];
          qrho[i] = Real(r);
          qp[i] = Real(e.pressure7(r) / (r * r));
          qc[i] = Real(e.soundSpeed7(r, c0));
        }
      } else if (eos) {
#pragma omp for schedule(static) nowait
        for (std::size_t i = 0; i < count; ++i) {
          const double r = prho[i];
          qrho[i] = Real(r);
          prho2[i] = Real(e.pressure(r) / (r * r));
          c[i] = Real(e.soundSpeed(r));
        }
      } else {
#pragma omp for simd schedule(static) nowait
        for (std::size_t i = 0; i < count; ++i) qrho[i] = Real(prho[i]);
      }
      if (full) {
        const double* __restrict pm = P.mass.data();
        const std::int32_t* __restrict pk = P.kind.data();
        Real* __restrict qm = m.data();
        Real* __restrict qf = fluid.data();
#pragma omp for simd schedule(static) nowait
        for (std::size_t i = 0; i < count; ++i) {
          qm[i] = Real(pm[i]);
          qf[i] = pk[i] == fluidKind ? Real(1) : Real(0);
        }
      }
    }
    if (full) {
      for (std::size_t i = n; i < size; ++i) {  // padding: massless, at rest
        for (int d = 0; d < D; ++d) v[d][i] = 0;
        rho[i] = 1;
        prho2[i] = c[i] = m[i] = fluid[i] = 0;
      }
      countFluidBefore(P, fluidBefore);
      layout = order;
    }
  }
  std::size_t bytes() const {
    return (D * v[0].capacity() + 5 * rho.capacity()) * sizeof(Real) +
           fluidBefore.capacity() * sizeof(std::uint32_t);
  }
  /// Whether the stencil of a cell holds any fluid particle: boundary
  /// particles without one have zero rates and need no pair loop.
  bool fluidNear(const CellGrid<D>& grid, std::int64_t first, std::int64_t last) const {
    bool any = false;
    grid.forEachStencilRun(first, last, kReach<D>, [&](std::uint32_t b, std::uint32_t e) {
      any = any || fluidBefore[e] != fluidBefore[b];
    });
    return any;
  }
};

/// The buffer fields a pass reads besides the positions.
struct BufferFields {
  bool v = true, fluid = true, rho = true, thermo = true;  // thermo: p / rho^2 and c
};

/// Copies the runs [b, e) of Packed P one after the other into buffer B:
/// every field the flags name and the positions relative to `origin`, in
/// one loop per run (a loop per field and run cost as much in loop
/// overhead as in copying: bench2d's 2D runs are ~24 particles). Whole
/// kSimdPad-wide chunks: what a chunk writes past a run's end is
/// overwritten by the next run or the padding. The positions are the
/// particles' own arrays, without padding: near their end, one by one.
template <int D, bool V, bool Fluid, bool Rho, bool Thermo>
void copyRuns(NeighborBuffer<D>& B, const Packed<D>& P, const double* origin,
              const std::array<std::uint32_t, 2>* runs, int nruns) {
  std::size_t n = 0;
  for (int r = 0; r < nruns; ++r) {
    const std::uint32_t b = runs[r][0];
    const std::size_t len = runs[r][1] - b, avail = P.n - b;
    Real* __restrict bx[D];
    const double* __restrict px[D];
    Real* __restrict bv[D];
    const Real* __restrict pv[D];
    for (int d = 0; d < D; ++d) {
      bx[d] = B.x[d].data() + n;
      px[d] = P.x[d] + b;
      bv[d] = B.v[d].data() + n;
      pv[d] = P.v[d].data() + b;
    }
    Real* __restrict bm = B.m.data() + n;
    Real* __restrict bf = B.fluid.data() + n;
    Real* __restrict brho = B.rho.data() + n;
    Real* __restrict bp = B.prho2.data() + n;
    Real* __restrict bc = B.c.data() + n;
    const Real* __restrict pm = P.m.data() + b;
    const Real* __restrict pf = P.fluid.data() + b;
    const Real* __restrict prho = P.rho.data() + b;
    const Real* __restrict pp = P.prho2.data() + b;
    const Real* __restrict pc = P.c.data() + b;
    auto others = [&](std::size_t k) {  // the padded fields, one chunk from k
#pragma omp simd
      for (int l = 0; l < kSimdPad; ++l) {
        const std::size_t i = k + std::size_t(l);
        if constexpr (V)
          for (int d = 0; d < D; ++d) bv[d][i] = pv[d][i];
        bm[i] = pm[i];
        if constexpr (Fluid) bf[i] = pf[i];
        if constexpr (Rho) brho[i] = prho[i];
        if constexpr (Thermo) {
          bp[i] = pp[i];
          bc[i] = pc[i];
        }
      }
    };
    std::size_t k = 0;
    for (; k < len && k + kSimdPad <= avail; k += kSimdPad) {
#pragma omp simd
      for (int l = 0; l < kSimdPad; ++l)
        for (int d = 0; d < D; ++d)
          bx[d][k + std::size_t(l)] = Real(px[d][k + std::size_t(l)] - origin[d]);
      others(k);
    }
    for (std::size_t i = k; i < len; ++i)
      for (int d = 0; d < D; ++d) bx[d][i] = Real(px[d][i] - origin[d]);
    for (; k < len; k += kSimdPad) others(k);
    n += len;
  }
}

/// Copies the stencil of the cells first..last into the buffer (the fields
/// `f` names and the positions, relative to `origin`: copyRuns()), and pads
/// it to a multiple of kSimdPad with massless far-away entries.
template <int D>
void fillBuffer(NeighborBuffer<D>& B, const CellGrid<D>& grid, std::int64_t first,
                std::int64_t last, const Packed<D>& P, const double* origin, BufferFields f) {
  constexpr int kMaxRuns = D == 2 ? 2 * kReach<D> + 1 : (2 * kReach<D> + 1) * (2 * kReach<D> + 1);
  std::array<std::array<std::uint32_t, 2>, kMaxRuns> runs;
  int nruns = 0;
  std::size_t n = 0;
  grid.forEachStencilRun(first, last, kReach<D>, [&](std::uint32_t b, std::uint32_t e) {
    runs[static_cast<std::size_t>(nruns++)] = {b, e};
    n += e - b;
  });
  B.ensure(n + 2 * kSimdPad);
  const auto* r = runs.data();
  if (f.v && f.fluid && f.rho && f.thermo)  // the full evaluation
    copyRuns<D, true, true, true, true>(B, P, origin, r, nruns);
  else if (f.v && f.fluid && f.rho && !f.thermo)  // continuity with diffusion
    copyRuns<D, true, true, true, false>(B, P, origin, r, nruns);
  else if (f.v && f.fluid && !f.rho && !f.thermo)  // continuity
    copyRuns<D, true, true, false, false>(B, P, origin, r, nruns);
  else if (!f.v && !f.fluid && f.rho && !f.thermo)  // Shepard
    copyRuns<D, false, false, true, false>(B, P, origin, r, nruns);
  else  // (no pass asks for these) every field
    copyRuns<D, true, true, true, true>(B, P, origin, r, nruns);
  auto pad = [n](std::vector<Real>& field, Real value) {
    Real* __restrict dst = field.data() + n;
#pragma omp simd
    for (int l = 0; l < kSimdPad; ++l) dst[l] = value;
  };
  for (int d = 0; d < D; ++d) {
    pad(B.x[d], kFar);
    if (f.v) pad(B.v[d], 0);
  }
  pad(B.m, 0);
  if (f.fluid) pad(B.fluid, 0);
  if (f.rho) pad(B.rho, 1);
  if (f.thermo) {
    pad(B.prho2, 0);
    pad(B.c, 0);
  }
  B.n = (n + kSimdPad - 1) / kSimdPad * kSimdPad;
}

/// fn(kernel) with the kernel `t` names, of smoothing length h, in the
/// pair loops' precision (Real) or another (the boundary models': double).
template <int D, class T = Real, class Fn>
void dispatchKernel(KernelType t, double h, Fn&& fn) {
  if (t == KernelType::CubicSpline)
    fn(CubicSpline<D, T>(h));
  else
    fn(WendlandC2<D, T>(h));
}

/// The target groups: runs of at most kGroup<D> active cells of one row
/// along x that share one buffer (the union of their stencils), and their
/// split among the threads.
struct TargetGroups {
  /// first[g]: the index into grid.activeCells() of group g's first cell;
  /// first.back() the number of active cells.
  std::vector<std::uint32_t> first;
  /// Thread t of `threads` takes the groups split[t] .. split[t+1] - 1.
  std::vector<std::uint32_t> split;
  int threads = 0;
  std::vector<double> work;  ///< each group's estimated work (cellGroups)
  std::size_t bytes() const {
    return (first.capacity() + split.capacity()) * sizeof(std::uint32_t) +
           work.capacity() * sizeof(double);
  }
};

/// The groups of the grid's order, and their split among `threads`
/// threads into contiguous runs of about equal work. A run of the sorted
/// order, so that each thread reads and writes mostly the particles whose
/// fields it packed and integrates itself (those are split evenly by
/// count, static schedules): with small dynamic chunks of groups instead,
/// bench2d's buffer fills read lines from the other core's cache, and a
/// step went 1.5x faster from one thread to two instead of 1.83x. The
/// work of a group: each target runs the buffer's candidates padded to
/// kSimdPad, plus ~20 lanes' worth of its own (the sums, its rates), and
/// the fill copies each candidate once (~1/2 lane); a group whose stencil
/// holds no fluid is skipped (1 per target). The two threads' busy times
/// in the pair passes of a whole bench2d run come out equal; against a
/// split by particle count its time to solution did not change measurably.
template <int D>
void cellGroups(const CellGrid<D>& grid, const std::vector<std::uint32_t>& fluidBefore, int threads,
                TargetGroups& out) {
  const auto& active = grid.activeCells();
  const std::int64_t nx = grid.dims()[0];
  out.first.clear();
  std::int64_t key = -1;
  for (std::size_t k = 0; k < active.size(); ++k) {
    const std::int64_t c = active[k];
    const std::int64_t row = c / nx, x = c - row * nx;
    const std::int64_t g = row * ((nx + kGroup<D> - 1) / kGroup<D>)+x / kGroup<D>;
    if (g != key) out.first.push_back(static_cast<std::uint32_t>(k));
    key = g;
  }
  out.first.push_back(static_cast<std::uint32_t>(active.size()));
  const std::size_t ng = out.first.size() - 1;
  const auto T = static_cast<std::size_t>(threads);
  out.threads = threads;
  out.split.assign(T + 1, static_cast<std::uint32_t>(ng));
  out.split[0] = 0;
  if (ng == 0) return;
  std::vector<double>& work = out.work;
  work.resize(ng);
  const std::int64_t count = static_cast<std::int64_t>(ng);
#pragma omp parallel for schedule(static)
  for (std::int64_t g = 0; g < count; ++g) {
    const std::int64_t c0 = active[out.first[static_cast<std::size_t>(g)]];
    const std::int64_t c1 = active[out.first[static_cast<std::size_t>(g) + 1] - 1];
    const double targets = grid.cellStart(c1 + 1) - grid.cellStart(c0);
    std::uint32_t candidates = 0;
    bool wet = false;
    grid.forEachStencilRun(c0, c1, kReach<D>, [&](std::uint32_t b, std::uint32_t e) {
      candidates += e - b;
      wet = wet || fluidBefore[e] != fluidBefore[b];
    });
    const double lanes = double((candidates + kSimdPad - 1) / kSimdPad * kSimdPad);
    work[static_cast<std::size_t>(g)] = wet ? targets * (lanes + 20.0) + 0.5 * candidates : targets;
  }
  double total = 0;
  for (const double w : work) total += w;
  double sum = 0;
  std::size_t t = 1;
  for (std::size_t g = 0; g < ng && t < T; ++g) {
    while (t < T && sum >= total * double(t) / double(T))
      out.split[t++] = static_cast<std::uint32_t>(g);
    sum += work[g];
  }
}

/// Inside a parallel region: calls fn(first, last, begin, end) for each
/// target group (its first and last cells and its particles), each thread
/// its run of the split (an even split of the groups if the region runs
/// another number of threads). Each particle's result depends only on its
/// group's buffer, so the split does not change any bit. One call site of
/// fn: with a second one (an omp for over the groups for the other case)
/// g++ compiled the pair loops less well and both threads ran 20 % slower.
template <int D, class Fn>
void forEachGroup(const CellGrid<D>& grid, const TargetGroups& groups, Fn&& fn) {
  const auto& active = grid.activeCells();
  const auto& first = groups.first;
  const std::size_t T = static_cast<std::size_t>(omp_get_num_threads());
  const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
  const std::size_t ng = first.size() - 1;
  const bool own = T == static_cast<std::size_t>(groups.threads);
  const std::size_t kb = own ? groups.split[t] : ng * t / T;
  const std::size_t ke = own ? groups.split[t + 1] : ng * (t + 1) / T;
  for (std::size_t k = kb; k < ke; ++k) {
    const std::int64_t c0 = active[first[k]];
    const std::int64_t c1 = active[first[k + 1] - 1];
    fn(c0, c1, grid.cellStart(c0), grid.cellStart(c1 + 1));
  }
}

/// The buffer origin of a cell: its first particle.
template <int D>
std::array<double, D> originOf(const Particles<D>& P, std::uint32_t first) {
  std::array<double, D> o;
  for (int d = 0; d < D; ++d) o[d] = P.x[d][first];
  return o;
}

}  // namespace
}  // namespace sph::detail
