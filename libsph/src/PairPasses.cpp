// The pair passes of one instruction set (PairPasses.hpp): compiled once
// per variant, each time with SPH_PASSES_ISA naming its namespace and
// SPH_PASSES_ISA_NAME its name (libsph/CMakeLists.txt).
#include "PairPasses.hpp"

#include <omp.h>

#include <cmath>
#include <limits>

#include "NeighborBuffers.hpp"
#include "PairTerms.hpp"

#ifndef SPH_PASSES_ISA
#error "SPH_PASSES_ISA must name the variant's namespace (libsph/CMakeLists.txt)"
#endif

namespace sph::detail::SPH_PASSES_ISA {
namespace {

PairConsts consts(const PassParams& p) {
  return {Real(p.h),     Real(p.eta2), Real(p.supp2), Real(p.q1),   Real(p.q2),   Real(p.visc2),
          Real(p.bvisc), Real(p.diff), Real(p.kH),    Real(p.g[0]), Real(p.g[1]), Real(p.g[2])};
}

template <int D>
class Passes final : public PairPasses<D> {
 public:
  void pack(const Particles<D>& P, const Murnaghan* eos, std::uint64_t layout) override {
    packed_.pack(P, eos, layout);
  }

  RateMaxima rates(Particles<D>& pts, const CellGrid<D>& grid, const PassParams& prm,
                   std::array<std::vector<double>, D>& fpress,
                   std::array<std::vector<double>, D>& fvisc) override {
    const Murnaghan& eos = prm.eos;
    const PairConsts pc = consts(prm);
    const bool diffuse = prm.diffuse;
    const bool laminar = prm.visc2 != 0.0;  // the laminar terms are zero without viscosity
    const auto& g = prm.g;
    // The largest density instead of the largest sound speed: c(rho) is
    // increasing, so c(max rho) is the max of c, bit for bit (c0 r^3 for
    // gamma = 7), for one EOS evaluation instead of one per particle.
    double rhomax = -1.0, mumax = 0.0, amax2 = 0.0;
    Real gap2 = kFar;  // nearest fluid-boundary pair
    prepareBuffers();
    const TargetGroups& gr = groups(grid);  // before the threads start
    dispatchKernel<D>(prm.kernel, prm.h, [&](const auto& kern) {
#pragma omp parallel reduction(max : rhomax, mumax, amax2) reduction(min : gap2)
      {
        NeighborBuffer<D>& B = buffer();
        // The fluid targets' lanes, reduced eight at a time (laneSums8):
        // the acceleration's and the continuity rate's. The max |mu_ij|
        // stays in lanes (mm) until the thread's targets are done.
        SumBatch<D + 1> batch;
        Lanes mm{};
        auto flush = [&] {
          Real s[D + 1][SumBatch<D + 1>::kSize];
          batch.sums(s);
          for (int k = 0; k < batch.n; ++k) {
            const std::uint32_t i = batch.index[k];
            double a2 = 0.0;
            for (int d = 0; d < D; ++d) {
              const double acc = double(s[d][k]) + g[d];
              pts.a[d][i] = acc;
              a2 += acc * acc;
            }
            pts.drho[i] = s[D][k];
            amax2 = std::max(amax2, a2);
          }
          batch.n = 0;
        };
        forEachGroup<D>(
            grid, gr, [&](std::int64_t first, std::int64_t last, std::uint32_t b, std::uint32_t e) {
              if (packed_.fluidBefore[e] == packed_.fluidBefore[b] &&
                  !packed_.fluidNear(grid, first, last)) {
                // Dry boundary (its acceleration, Particles::a, is not the
                // evaluation's to set).
                for (std::uint32_t i = b; i < e; ++i) pts.drho[i] = 0.0;
                return;
              }
              const auto origin = originOf(pts, b);
              fillBuffer(B, grid, first, last, packed_, origin.data(), BufferFields{});
              for (std::uint32_t i = b; i < e; ++i) {
                const Target<D> ti = target(pts, packed_, i, origin.data());
                rhomax = std::max(rhomax, pts.rho[i]);
                if (pts.isStructure(i)) {
                  double ap[D], av[D];
                  Real g2;
                  structureRates<D>(kern, pc, B, ti, ap, av, pts.drho[i], g2);
                  gap2 = std::min(gap2, g2);
                  for (int d = 0; d < D; ++d) {
                    fpress[d][i] = pts.mass[i] * ap[d];
                    fvisc[d][i] = pts.mass[i] * av[d];
                  }
                  continue;
                }
                if (!pts.isFluid(i)) {
                  Real g2;
                  pts.drho[i] = densityRate<D, true, false, true>(kern, pc, B, ti, &g2);
                  gap2 = std::min(gap2, g2);
                  if (pts.group[i] <= -2) {  // a named wall's: the fluid's force on it
                    // (its density rate stays the wall's own, bit for bit)
                    double ap[D], av[D], drho;
                    structureRates<D>(kern, pc, B, ti, ap, av, drho, g2);
                    for (int d = 0; d < D; ++d) {
                      fpress[d][i] = pts.mass[i] * ap[d];
                      fvisc[d][i] = pts.mass[i] * av[d];
                    }
                  }
                  continue;
                }
                batch.add(i);
                Lanes* acc[D];
                for (int d = 0; d < D; ++d) acc[d] = &batch.lanes(d);
                Lanes& dr = batch.lanes(D);
                if (laminar) {
                  if (diffuse)
                    fluidLanes<D, true, true>(kern, pc, B, ti, acc, dr, mm);
                  else
                    fluidLanes<D, false, true>(kern, pc, B, ti, acc, dr, mm);
                } else {
                  if (diffuse)
                    fluidLanes<D, true, false>(kern, pc, B, ti, acc, dr, mm);
                  else
                    fluidLanes<D, false, false>(kern, pc, B, ti, acc, dr, mm);
                }
                if (batch.full()) flush();
              }
            });
        flush();
        mumax = std::max(mumax, double(laneMax(mm)));  // the max of each target's
      }
    });
    const double gap =
        gap2 < kFar ? std::sqrt(double(gap2)) : std::numeric_limits<double>::infinity();
    const double cmax = rhomax > 0.0 ? eos.soundSpeed(rhomax) : 0.0;
    return {cmax, mumax, amax2, gap};
  }

  void density(Particles<D>& pts, const CellGrid<D>& grid, const PassParams& prm) override {
    const PairConsts pc = consts(prm);
    const bool diffuse = prm.diffuse;
    prepareBuffers();
    const TargetGroups& gr = groups(grid);  // before the threads start
    dispatchKernel<D>(prm.kernel, prm.h, [&](const auto& kern) {
#pragma omp parallel
      {
        NeighborBuffer<D>& B = buffer();
        forEachGroup<D>(
            grid, gr, [&](std::int64_t first, std::int64_t last, std::uint32_t b, std::uint32_t e) {
              if (packed_.fluidBefore[e] == packed_.fluidBefore[b] &&
                  !packed_.fluidNear(grid, first, last)) {
                for (std::uint32_t i = b; i < e; ++i) pts.drho[i] = 0.0;  // dry boundary
                return;
              }
              const auto origin = originOf(pts, b);
              // Continuity reads the densities for the diffusion term only.
              fillBuffer(B, grid, first, last, packed_, origin.data(),
                         {true, true, diffuse, false});
              for (std::uint32_t i = b; i < e; ++i) {
                const Target<D> ti = target(pts, packed_, i, origin.data());
                if (!pts.isFluid(i))
                  pts.drho[i] = densityRate<D, true, false>(kern, pc, B, ti);
                else if (diffuse)
                  pts.drho[i] = densityRate<D, false, true>(kern, pc, B, ti);
                else
                  pts.drho[i] = densityRate<D, false, false>(kern, pc, B, ti);
              }
            });
      }
    });
  }

  void shepard(const Particles<D>& pts, const CellGrid<D>& grid, const PassParams& prm,
               std::vector<double>& out) override {
    const PairConsts pc = consts(prm);
    prepareBuffers();
    const TargetGroups& gr = groups(grid);  // before the threads start
    dispatchKernel<D>(prm.kernel, prm.h, [&](const auto& kern) {
#pragma omp parallel
      {
        NeighborBuffer<D>& B = buffer();
        forEachGroup<D>(
            grid, gr, [&](std::int64_t first, std::int64_t last, std::uint32_t b, std::uint32_t e) {
              if (packed_.fluidBefore[e] == packed_.fluidBefore[b]) return;  // no fluid to filter
              const auto origin = originOf(pts, b);
              fillBuffer(B, grid, first, last, packed_, origin.data(), {false, false, true, false});
              for (std::uint32_t i = b; i < e; ++i)
                if (pts.isFluid(i))
                  out[i] = shepardDensity<D>(kern, pc, B, target(pts, packed_, i, origin.data()));
            });
      }
    });
  }

  std::size_t bytes() const override {
    std::size_t b = packed_.bytes();
    for (const auto& B : buffers_) b += B.bytes();
    return b + groups_.bytes();
  }

 private:
  /// Before each parallel region that calls buffer(): one buffer for each
  /// thread the region may run (the thread count can grow between steps).
  void prepareBuffers() {
    const auto n = static_cast<std::size_t>(omp_get_max_threads());
    if (buffers_.size() < n) buffers_.resize(n);
  }
  /// The target groups of the grid's current order and their split among
  /// the threads (built once per order and thread count).
  const TargetGroups& groups(const CellGrid<D>& grid) {
    const int threads = omp_get_max_threads();
    if (groupsLayout_ != packed_.layout || groups_.threads != threads) {
      cellGroups(grid, packed_.fluidBefore, threads, groups_);
      groupsLayout_ = packed_.layout;
    }
    return groups_;
  }
  NeighborBuffer<D>& buffer() {
    return buffers_.at(static_cast<std::size_t>(omp_get_thread_num()));
  }

  Packed<D> packed_;                        // what the pair loops read
  std::vector<NeighborBuffer<D>> buffers_;  // one per thread
  TargetGroups groups_;                     // cellGroups() of the last order
  std::uint64_t groupsLayout_ = ~std::uint64_t(0);
};

}  // namespace

template <int D>
std::unique_ptr<PairPasses<D>> make() {
  return std::make_unique<Passes<D>>();
}
template std::unique_ptr<PairPasses<2>> make<2>();
template std::unique_ptr<PairPasses<3>> make<3>();

}  // namespace sph::detail::SPH_PASSES_ISA
