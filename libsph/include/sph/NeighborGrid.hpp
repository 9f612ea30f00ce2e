#pragma once
/// \file NeighborGrid.hpp
/// Cell-linked list over a fixed domain, with particles kept sorted by cell:
/// after sort(), the particles of cell c are [cellStart(c), cellStart(c+1)),
/// and cells are numbered with x fastest so that a row of cells along x is
/// one contiguous range of particles.
#include <array>
#include <cstdint>
#include <sph/Params.hpp>
#include <vector>

namespace sph {

template <int D>
class CellGrid {
 public:
  CellGrid() = default;
  /// Cells of size >= cell_size covering `domain`.
  CellGrid(const Box& domain, double cell_size);

  /// Cell of a position, or -1 outside the domain. Inline, with the
  /// reciprocal of the cell size: the sort and the outside check call it for
  /// every particle each step (with it, bench2d's sort phase went from 13.7
  /// to 11.9 ns per particle-step on one thread).
  std::int64_t cellOf(const std::array<double, D>& pos) const {
    std::int64_t c = 0;
    std::int64_t stride = 1;
    for (int d = 0; d < D; ++d) {
      const double s = (pos[d] - origin_[d]) * inv_cell_;
      if (!(s >= 0.0) || s >= dims_[d]) return -1;  // also rejects NaN
      c += static_cast<std::int64_t>(s) * stride;
      stride *= dims_[d];
    }
    return c;
  }

  /// Counting sort by cell (stable): fills `order` so that the sorted
  /// particle k is the old particle order[k], and the cell ranges. Returns
  /// false, the cell ranges left as they were, if a position is outside
  /// the domain (or NaN): the caller removes it and sorts again (the check
  /// comes free with the cells the sort computes).
  [[nodiscard]] bool sort(const std::array<std::vector<double>, D>& x,
                          std::vector<std::uint32_t>& order);

  std::int64_t cellCount() const { return ncells_; }
  /// The cells holding particles, in increasing order (set by sort()).
  const std::vector<std::uint32_t>& activeCells() const { return active_; }
  const std::array<int, D>& dims() const { return dims_; }
  double cellSize() const { return cell_; }
  std::uint32_t cellStart(std::int64_t c) const { return start_[c]; }
  const std::vector<std::uint32_t>& starts() const { return start_; }

  /// Cell coordinates of a linear cell index.
  std::array<int, D> coords(std::int64_t c) const;
  std::int64_t index(const std::array<int, D>& ijk) const;

  /// Calls f(begin, end) for each contiguous particle range of the cells
  /// within `reach` cells of cell c (rows along x are one range each).
  template <class F>
  void forEachStencilRun(std::int64_t c, int reach, F&& f) const {
    forEachStencilRun(c, c, reach, f);
  }
  /// The same for the cells first..last of one row along x (the union of
  /// their stencils: rows along x from first's x - reach to last's + reach).
  template <class F>
  void forEachStencilRun(std::int64_t first, std::int64_t last, int reach, F&& f) const {
    const auto ijk = coords(first);
    const int xend = ijk[0] + static_cast<int>(last - first);
    const int xlo = ijk[0] - reach < 0 ? 0 : ijk[0] - reach;
    const int xhi = xend + reach >= dims_[0] ? dims_[0] - 1 : xend + reach;
    auto run = [&](std::int64_t rowBase) {
      const std::uint32_t b = start_[rowBase + xlo];
      const std::uint32_t e = start_[rowBase + xhi + 1];
      if (e > b) f(b, e);
    };
    if constexpr (D == 2) {
      for (int j = ijk[1] - reach; j <= ijk[1] + reach; ++j)
        if (j >= 0 && j < dims_[1]) run(std::int64_t(j) * dims_[0]);
    } else {
      for (int k = ijk[2] - reach; k <= ijk[2] + reach; ++k) {
        if (k < 0 || k >= dims_[2]) continue;
        for (int j = ijk[1] - reach; j <= ijk[1] + reach; ++j)
          if (j >= 0 && j < dims_[1]) run((std::int64_t(k) * dims_[1] + j) * dims_[0]);
      }
    }
  }

  /// Calls f(j) for every particle j in the cells that can hold points
  /// within `radius` of `pos` (a superset: the caller tests the distance).
  template <class F>
  void forEachCandidate(const std::array<double, D>& pos, double radius, F&& f) const {
    forEachCandidateRun(pos, radius, [&](std::uint32_t b, std::uint32_t e) {
      for (std::uint32_t j = b; j < e; ++j) f(j);
    });
  }
  /// The same as contiguous particle ranges f(begin, end), one per row of
  /// cells along x (possibly empty).
  template <class F>
  void forEachCandidateRun(const std::array<double, D>& pos, double radius, F&& f) const {
    std::array<int, D> lo, hi;
    for (int d = 0; d < D; ++d) {
      lo[d] = static_cast<int>((pos[d] - radius - origin_[d]) / cell_);
      hi[d] = static_cast<int>((pos[d] + radius - origin_[d]) / cell_);
      lo[d] = lo[d] < 0 ? 0 : lo[d];
      hi[d] = hi[d] >= dims_[d] ? dims_[d] - 1 : hi[d];
      if (pos[d] + radius < origin_[d] || lo[d] > hi[d]) return;
    }
    std::array<int, D> ijk = lo;
    auto row = [&]() {
      ijk[0] = lo[0];
      const std::int64_t b = index(ijk);
      f(start_[b], start_[b + hi[0] - lo[0] + 1]);
    };
    if constexpr (D == 2) {
      for (ijk[1] = lo[1]; ijk[1] <= hi[1]; ++ijk[1]) row();
    } else {
      for (ijk[2] = lo[2]; ijk[2] <= hi[2]; ++ijk[2])
        for (ijk[1] = lo[1]; ijk[1] <= hi[1]; ++ijk[1]) row();
    }
  }

  std::size_t bytes() const {
    std::size_t b = start_.capacity() + cellIds_.capacity() + active_.capacity();
    for (const auto* v : {&hist_, &act_})
      for (const auto& h : *v) b += h.capacity();
    return b * sizeof(std::uint32_t);
  }

 private:
  std::array<double, D> origin_{};
  std::array<int, D> dims_{};
  double cell_ = 1.0, inv_cell_ = 1.0;
  std::int64_t ncells_ = 0;
  std::vector<std::uint32_t> start_;    // ncells + 1
  std::vector<std::uint32_t> cellIds_;  // scratch: cell of each particle
  std::vector<std::uint32_t> active_;
  // Scratch of the parallel sort, one of each per thread: the counts (then
  // cursors) over the cell range of its particles, the active cells of its
  // share of the cells.
  std::vector<std::vector<std::uint32_t>> hist_, act_;
};

}  // namespace sph
