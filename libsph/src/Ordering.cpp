#include "Ordering.hpp"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <type_traits>

namespace sph::detail {

namespace {
/// The face of the domain a particle at x passed farthest (0 xmin, 1 xmax,
/// ... 5 zmax), or 6 when x is not finite.
template <int D>
int departureFace(const std::array<double, D>& x, const Box& b) {
  int face = 6;
  double most = -std::numeric_limits<double>::infinity();
  for (int d = 0; d < D; ++d) {
    if (!std::isfinite(x[d])) return 6;
    if (b.min[d] - x[d] > most) most = b.min[d] - x[d], face = 2 * d;
    if (x[d] - b.max[d] > most) most = x[d] - b.max[d], face = 2 * d + 1;
  }
  return face;
}
}  // namespace

template <int D>
void removeOutside(Particles<D>& P, const CellGrid<D>& grid, OrderingScratch& s, const Box& domain,
                   const std::vector<DomainFace>& outflow, Departures& dep, double t) {
  // Called when the sort has found one outside (sortByCell), so no
  // separate count first.
  const std::size_t n = P.size();
  std::size_t keep = 0;
  std::vector<std::uint32_t>& order = s.order;
  order.clear();
  for (std::size_t i = 0; i < n; ++i) {
    std::array<double, D> pos;
    for (int d = 0; d < D; ++d) pos[d] = P.x[d][i];
    if (grid.cellOf(pos) >= 0) {
      order.push_back(static_cast<std::uint32_t>(i));
      ++keep;
      continue;
    }
    LostParticle gone{P.id[i], P.kind[i], P.group[i], {}, {}, t, departureFace<D>(pos, domain)};
    for (int d = 0; d < D; ++d) {
      gone.x[d] = P.x[d][i];
      gone.v[d] = P.v[d][i];
    }
    if (P.isFluid(i)) {
      const bool out = gone.face < 6 &&
                       std::find(outflow.begin(), outflow.end(),
                                 DomainFace{gone.face / 2, gone.face % 2 == 1}) != outflow.end();
      if (out) {
        ++dep.outflow_fluid;
        ++dep.outflow_by_face[static_cast<std::size_t>(gone.face)];
        dep.outflow_mass += P.mass[i];
        continue;
      }
      ++dep.lost_fluid;
      ++dep.lost_by_face[static_cast<std::size_t>(gone.face)];
    } else {
      ++dep.lost_boundary;
      if (P.isStructure(i)) {
        ++dep.lost_structure;
        dep.last_structure = gone;
      }
    }
    dep.last_lost = gone;
  }
  if (keep == n) return;
  P.forEachField([&](auto& f) {
    for (std::size_t k = 0; k < keep; ++k) f[k] = f[order[k]];  // order[k] >= k: in place
    f.resize(keep);
  });
}

template <int D>
bool sortByCell(Particles<D>& P, CellGrid<D>& grid, OrderingScratch& s) {
  std::vector<std::uint32_t>& order = s.order;
  if (!grid.sort(P.x, order)) return false;
  const std::size_t n = P.size();
  s.f64.resize(n);
  s.i32.resize(n);
  // The particles come sorted from the last step, and most stay in their
  // cells: order[k] == k but in a few runs (bench2d: 70-100 % of the
  // indices stay, in up to ~50 runs), and only those are moved. For k in a
  // run order[k] is in a run too (a permutation), so each field is
  // gathered from its unchanged self into the scratch over the runs, and
  // copied back after a barrier. The threads split the runs' total length.
  const int nt = omp_get_max_threads();
  s.threadRuns.resize(static_cast<std::size_t>(nt));
#pragma omp parallel num_threads(nt)
  {
    const std::size_t T = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
    auto& mine = s.threadRuns[t];
    mine.clear();
    const std::size_t b = n * t / T, e = n * (t + 1) / T;
    for (std::size_t k = b; k < e;) {
      if (order[k] == k) {
        ++k;
        continue;
      }
      const std::size_t a = k;
      while (k < e && order[k] != k) ++k;
      mine.push_back({static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(k)});
    }
#pragma omp barrier
#pragma omp single
    {
      s.runs.clear();
      for (std::size_t k = 0; k < T; ++k)
        s.runs.insert(s.runs.end(), s.threadRuns[k].begin(), s.threadRuns[k].end());
    }  // (implicit barrier)
    std::size_t moved = 0;
    for (const auto& r : s.runs) moved += r[1] - r[0];
    const std::size_t lo = moved * t / T, hi = moved * (t + 1) / T;
    // fn(a, b) over this thread's share [lo, hi) of the runs' indices.
    auto forShare = [&](auto&& fn) {
      std::size_t at = 0;  // indices of the runs before r
      for (const auto& r : s.runs) {
        const std::size_t len = r[1] - r[0];
        const std::size_t a = std::max(at, lo), z = std::min(at + len, hi);
        if (a < z) fn(r[0] + (a - at), r[0] + (z - at));
        at += len;
        if (at >= hi) break;
      }
    };
    // Each field through a scratch array (to: into its type, from: back).
    auto permute = [&](auto* f, auto* tmp, auto to, auto from) {
      forShare([&](std::size_t a, std::size_t z) {
        for (std::size_t k = a; k < z; ++k) tmp[k] = to(f[order[k]]);
      });
#pragma omp barrier
      forShare([&](std::size_t a, std::size_t z) {
        for (std::size_t k = a; k < z; ++k) f[k] = from(tmp[k]);
      });
    };
    auto same = [](auto x) { return x; };
    P.forEachField([&](auto& f) {
      using V = typename std::decay_t<decltype(f)>::value_type;
      if constexpr (std::is_same_v<V, double>) {
        // (The acceleration too: a placed structure particle's, set before
        // the sort, is the generalized wall's input to the next evaluation.)
        permute(f.data(), s.f64.data(), same, same);
      } else if constexpr (std::is_same_v<V, std::int64_t>) {
        // Through the double scratch bit for bit: one scratch array fewer.
        permute(
            f.data(), s.f64.data(), [](std::int64_t x) { return std::bit_cast<double>(x); },
            [](double x) { return std::bit_cast<std::int64_t>(x); });
      } else {
        permute(f.data(), s.i32.data(), same, same);
      }
    });
  }
  return true;
}

template void removeOutside<2>(Particles<2>&, const CellGrid<2>&, OrderingScratch&, const Box&,
                               const std::vector<DomainFace>&, Departures&, double);
template void removeOutside<3>(Particles<3>&, const CellGrid<3>&, OrderingScratch&, const Box&,
                               const std::vector<DomainFace>&, Departures&, double);
template bool sortByCell<2>(Particles<2>&, CellGrid<2>&, OrderingScratch&);
template bool sortByCell<3>(Particles<3>&, CellGrid<3>&, OrderingScratch&);

}  // namespace sph::detail
