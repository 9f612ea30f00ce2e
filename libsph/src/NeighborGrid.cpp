#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sph/Error.hpp>
#include <sph/NeighborGrid.hpp>

namespace sph {

template <int D>
CellGrid<D>::CellGrid(const Box& domain, double cell_size)
    : cell_(cell_size), inv_cell_(1.0 / cell_size) {
  if (!(cell_size > 0.0)) throw Error("neighbour grid: cell size must be > 0");
  ncells_ = 1;
  for (int d = 0; d < D; ++d) {
    const double extent = domain.max[d] - domain.min[d];
    if (!(extent > 0.0)) throw Error("neighbour grid: empty domain");
    origin_[d] = domain.min[d];
    dims_[d] = std::max(1, static_cast<int>(std::ceil(extent / cell_size)));
    ncells_ *= dims_[d];
  }
  if (ncells_ > std::numeric_limits<std::uint32_t>::max() / 2)
    throw Error("neighbour grid: the domain holds too many cells; shrink [domain] or coarsen");
  start_.assign(static_cast<std::size_t>(ncells_) + 1, 0);
}

template <int D>
std::array<int, D> CellGrid<D>::coords(std::int64_t c) const {
  std::array<int, D> ijk;
  for (int d = 0; d < D; ++d) {
    ijk[d] = static_cast<int>(c % dims_[d]);
    c /= dims_[d];
  }
  return ijk;
}

template <int D>
std::int64_t CellGrid<D>::index(const std::array<int, D>& ijk) const {
  std::int64_t c = 0;
  for (int d = D - 1; d >= 0; --d) c = c * dims_[d] + ijk[d];
  return c;
}

template <int D>
bool CellGrid<D>::sort(const std::array<std::vector<double>, D>& x,
                       std::vector<std::uint32_t>& order) {
  const std::size_t n = x[0].size();
  cellIds_.resize(n);
  order.resize(n);
  start_[0] = 0;
  const int nt = omp_get_max_threads();
  // Per thread: the cell range [lo, hi] of its block of particles.
  std::vector<std::int64_t> lo(static_cast<std::size_t>(nt)), hi(static_cast<std::size_t>(nt));
  for (auto* v : {&hist_, &act_})
    if (v->size() < static_cast<std::size_t>(nt)) v->resize(static_cast<std::size_t>(nt));
  std::vector<std::uint32_t> blockSum(static_cast<std::size_t>(nt));
  bool parallel = nt > 1, outside = false;
#pragma omp parallel num_threads(nt)
  {
    const std::size_t T = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t b = n * t / T, e = n * (t + 1) / T;
    std::int64_t cmin = ncells_, cmax = -1;
    for (std::size_t i = b; i < e; ++i) {
      std::array<double, D> p;
      for (int d = 0; d < D; ++d) p[d] = x[d][i];
      const std::int64_t c = cellOf(p);  // -1 outside: then cmin < 0
      cellIds_[i] = static_cast<std::uint32_t>(c);
      cmin = std::min(cmin, c);
      cmax = std::max(cmax, c);
    }
    lo[t] = cmin;
    hi[t] = cmax;
#pragma omp barrier
#pragma omp single
    {
      // The particles come sorted from the last step but for the few that
      // changed cells, so the blocks' cell ranges barely overlap; when they
      // do (the first sort, or fewer threads than the region asked for),
      // the serial sort below.
      std::int64_t span = 0;
      for (std::size_t k = 0; k < T; ++k) {
        span += std::max<std::int64_t>(0, hi[k] - lo[k] + 1);
        outside = outside || lo[k] < 0;
      }
      parallel = parallel && T == static_cast<std::size_t>(nt) && span <= 2 * ncells_ + 1024;
    }
    if (parallel && !outside) {
      // 1. Each thread counts its block's particles per cell of its range.
      std::vector<std::uint32_t>& h = hist_[t];
      const std::int64_t width = hi[t] >= lo[t] ? hi[t] - lo[t] + 1 : 0;
      h.assign(static_cast<std::size_t>(width), 0u);
      for (std::size_t i = b; i < e; ++i) ++h[cellIds_[i] - lo[t]];
#pragma omp barrier
      // 2. Cell counts (threads split the cells), then their prefix sum.
      //    Each block's counts are added over the cells its range shares
      //    with this thread's (most cells are in one block's range or in
      //    none: a per-cell test of every block cost more than the sort).
      const std::int64_t c0 = ncells_ * std::int64_t(t) / std::int64_t(T);
      const std::int64_t c1 = ncells_ * std::int64_t(t + 1) / std::int64_t(T);
      std::uint32_t* const cnt = start_.data() + 1;  // cnt[c] = start_[c + 1]
      std::fill(cnt + c0, cnt + c1, 0u);
      for (std::size_t k = 0; k < T; ++k) {
        const std::int64_t a = std::max(c0, lo[k]), z = std::min(c1 - 1, hi[k]);
        const std::uint32_t* hk = hist_[k].data();
        for (std::int64_t c = a; c <= z; ++c) cnt[c] += hk[c - lo[k]];
      }
      std::uint32_t sum = 0;
      std::vector<std::uint32_t>& mine = act_[t];
      mine.clear();
      for (std::int64_t c = c0; c < c1; ++c) {
        const std::uint32_t m = cnt[c];
        if (m) mine.push_back(static_cast<std::uint32_t>(c));
        cnt[c] = sum += m;
      }
      blockSum[t] = sum;
#pragma omp barrier
      std::uint32_t before = 0;  // particles in the cells of the threads before
      for (std::size_t k = 0; k < t; ++k) before += blockSum[k];
      if (before)
        for (std::int64_t c = c0; c < c1; ++c) cnt[c] += before;
#pragma omp barrier
      // 3. The counts become cursors in place, each cell by the thread that
      //    summed it in step 2: the cell's start plus the particles of the
      //    earlier blocks there (stable). The blocks from the last down, so
      //    that the earlier blocks' counts are still counts.
      for (std::size_t k = T; k-- > 0;) {
        const std::int64_t a = std::max(c0, lo[k]), z = std::min(c1 - 1, hi[k]);
        std::uint32_t* hk = hist_[k].data();
        for (std::int64_t c = a; c <= z; ++c) {
          std::uint32_t run = start_[c];
          for (std::size_t j = 0; j < k; ++j)
            if (c >= lo[j] && c <= hi[j]) run += hist_[j][static_cast<std::size_t>(c - lo[j])];
          hk[c - lo[k]] = run;
        }
      }
#pragma omp barrier
      for (std::size_t i = b; i < e; ++i)
        order[h[cellIds_[i] - lo[t]]++] = static_cast<std::uint32_t>(i);
    }
  }
  if (outside) return false;
  if (parallel) {
    active_.clear();
    for (std::size_t k = 0; k < static_cast<std::size_t>(nt); ++k)
      active_.insert(active_.end(), act_[k].begin(), act_[k].end());
    return true;
  }
  std::fill(start_.begin(), start_.end(), 0u);
  for (std::size_t i = 0; i < n; ++i) ++start_[cellIds_[i] + 1];
  for (std::int64_t c = 0; c < ncells_; ++c) start_[c + 1] += start_[c];
  // Scatter in particle order: stable, so the order inside a cell is kept.
  // start_[c] serves as cell c's cursor, which ends at its end, the next
  // cell's start: shifting by one restores the starts.
  for (std::size_t i = 0; i < n; ++i) order[start_[cellIds_[i]]++] = static_cast<std::uint32_t>(i);
  for (std::int64_t c = ncells_; c > 0; --c) start_[c] = start_[c - 1];
  start_[0] = 0;
  active_.clear();
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t c = cellIds_[order[k]];
    if (active_.empty() || active_.back() != c) active_.push_back(c);
  }
  return true;
}

template class CellGrid<2>;
template class CellGrid<3>;

}  // namespace sph
