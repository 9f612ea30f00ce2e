#include "Ordering.hpp"

#include <bit>
#include <type_traits>

namespace sph::detail {

template <int D>
void removeOutside(Particles<D>& P, const CellGrid<D>& grid, OrderingScratch& s,
                   std::size_t& lostFluid, std::size_t& lostBoundary, LostParticle& last,
                   double t) {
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
    if (P.isFluid(i))
      ++lostFluid;
    else
      ++lostBoundary;
    last = LostParticle{P.id[i], P.kind[i], {}, {}, t};
    for (int d = 0; d < D; ++d) {
      last.x[d] = P.x[d][i];
      last.v[d] = P.v[d][i];
    }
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
  auto permute = [&](auto& f, auto& tmp) {
    tmp.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < n; ++k) tmp[k] = f[order[k]];
    f.swap(tmp);
  };
  P.forEachField([&](auto& f) {
    using T = typename std::decay_t<decltype(f)>::value_type;
    if constexpr (std::is_same_v<T, double>) {
      for (int d = 0; d < D; ++d)
        if (&f == &P.a[d]) return;  // not carried: the next evaluation sets it
      permute(f, s.f64);
    } else if constexpr (std::is_same_v<T, std::int64_t>) {
      // Through the double scratch bit for bit: one scratch array fewer.
      std::vector<double>& tmp = s.f64;
      tmp.resize(n);
#pragma omp parallel for schedule(static)
      for (std::size_t k = 0; k < n; ++k) tmp[k] = std::bit_cast<double>(f[order[k]]);
#pragma omp parallel for schedule(static)
      for (std::size_t k = 0; k < n; ++k) f[k] = std::bit_cast<std::int64_t>(tmp[k]);
    } else {
      permute(f, s.i32);
    }
  });
  return true;
}

template void removeOutside<2>(Particles<2>&, const CellGrid<2>&, OrderingScratch&, std::size_t&,
                               std::size_t&, LostParticle&, double);
template void removeOutside<3>(Particles<3>&, const CellGrid<3>&, OrderingScratch&, std::size_t&,
                               std::size_t&, LostParticle&, double);
template bool sortByCell<2>(Particles<2>&, CellGrid<2>&, OrderingScratch&);
template bool sortByCell<3>(Particles<3>&, CellGrid<3>&, OrderingScratch&);

}  // namespace sph::detail
