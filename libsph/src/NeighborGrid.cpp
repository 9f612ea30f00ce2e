#include <cmath>
#include <limits>
#include <sph/Error.hpp>
#include <sph/NeighborGrid.hpp>

namespace sph {

template <int D>
CellGrid<D>::CellGrid(const Box& domain, double cell_size) : cell_(cell_size) {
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
std::int64_t CellGrid<D>::cellOf(const std::array<double, D>& pos) const {
  std::int64_t c = 0;
  std::int64_t stride = 1;
  for (int d = 0; d < D; ++d) {
    const double s = (pos[d] - origin_[d]) / cell_;
    if (!(s >= 0.0) || s >= dims_[d]) return -1;  // also rejects NaN
    c += static_cast<std::int64_t>(s) * stride;
    stride *= dims_[d];
  }
  return c;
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
void CellGrid<D>::sort(const std::array<std::vector<double>, D>& x,
                       std::vector<std::uint32_t>& order) {
  const std::size_t n = x[0].size();
  cellIds_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::array<double, D> p;
    for (int d = 0; d < D; ++d) p[d] = x[d][i];
    const std::int64_t c = cellOf(p);
    cellIds_[i] = static_cast<std::uint32_t>(c);  // caller guarantees c >= 0
  }
  std::fill(start_.begin(), start_.end(), 0u);
  for (std::size_t i = 0; i < n; ++i) ++start_[cellIds_[i] + 1];
  for (std::int64_t c = 0; c < ncells_; ++c) start_[c + 1] += start_[c];
  order.resize(n);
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
}

template class CellGrid<2>;
template class CellGrid<3>;

}  // namespace sph
