// The cell-linked list against brute force on random particles.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <limits>
#include <random>
#include <set>
#include <sph/NeighborGrid.hpp>

#include "Ordering.hpp"

namespace {

template <int D>
void compareWithBruteForce(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t n = 1500;
  const double h = 0.04;
  std::array<std::vector<double>, D> x;
  for (int d = 0; d < D; ++d) {
    x[d].resize(n);
    for (auto& v : x[d]) v = u(rng);
  }
  sph::Box dom;
  for (int d = 0; d < D; ++d) {
    dom.min[d] = 0.0;
    dom.max[d] = 1.0;
  }
  sph::CellGrid<D> grid(dom, h);
  std::vector<std::uint32_t> order;
  ASSERT_TRUE(grid.sort(x, order));
  // Apply the permutation as the solver does.
  std::array<std::vector<double>, D> s;
  for (int d = 0; d < D; ++d) {
    s[d].resize(n);
    for (std::size_t k = 0; k < n; ++k) s[d][k] = x[d][order[k]];
  }
  // order is a permutation, and particles are grouped by cell in cell order.
  std::vector<std::uint32_t> sorted(order);
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(sorted[k], k);
  for (std::int64_t c = 0; c < grid.cellCount(); ++c)
    for (std::uint32_t i = grid.cellStart(c); i < grid.cellStart(c + 1); ++i) {
      std::array<double, D> p;
      for (int d = 0; d < D; ++d) p[d] = s[d][i];
      ASSERT_EQ(grid.cellOf(p), c);
    }

  const double r2max = 4.0 * h * h;
  auto dist2 = [&](std::size_t i, std::size_t j) {
    double r2 = 0.0;
    for (int d = 0; d < D; ++d) r2 += (s[d][i] - s[d][j]) * (s[d][i] - s[d][j]);
    return r2;
  };
  std::size_t pairs = 0;
  for (std::int64_t c = 0; c < grid.cellCount(); ++c) {
    for (std::uint32_t i = grid.cellStart(c); i < grid.cellStart(c + 1); ++i) {
      std::set<std::size_t> brute, stencil, query;
      for (std::size_t j = 0; j < n; ++j)
        if (dist2(i, j) < r2max) brute.insert(j);
      grid.forEachStencilRun(c, 2, [&](std::uint32_t b, std::uint32_t e) {
        for (std::uint32_t j = b; j < e; ++j)
          if (dist2(i, j) < r2max) stencil.insert(j);
      });
      std::array<double, D> p;
      for (int d = 0; d < D; ++d) p[d] = s[d][i];
      grid.forEachCandidate(p, 2.0 * h, [&](std::uint32_t j) {
        if (dist2(i, j) < r2max) query.insert(j);
      });
      ASSERT_EQ(brute, stencil) << "particle " << i;
      ASSERT_EQ(brute, query) << "particle " << i;
      pairs += brute.size();
    }
  }
  EXPECT_GT(pairs, n);  // the test saw real neighbours, not only self-pairs
}

TEST(CellGrid, EqualsBruteForce2D) { compareWithBruteForce<2>(1); }
TEST(CellGrid, EqualsBruteForce3D) { compareWithBruteForce<3>(2); }

TEST(CellGrid, OutsideIsMinusOne) {
  sph::Box dom;
  dom.max = {1.0, 1.0, 0.0};
  sph::CellGrid<2> g(dom, 0.1);
  EXPECT_EQ(g.cellOf({-0.01, 0.5}), -1);
  EXPECT_EQ(g.cellOf({0.5, 1.0}), -1);
  EXPECT_EQ(g.cellOf({0.05, 0.15}), 10);  // x fastest: (0, 1) -> 0 + 1 * 10
}

// sortByCell moves only the runs of particles whose index changes: every
// field must still end up where the plain permutation puts it (order[k]
// to k), the particles stably sorted by cell, at any thread count, over
// rounds in which a few particles change cells.
template <int D>
void sortByCellMovesEveryField(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  sph::Box dom;
  for (int d = 0; d < D; ++d) {
    dom.min[d] = 0.0;
    dom.max[d] = 1.0;
  }
  const int before = omp_get_max_threads();
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    sph::Particles<D> P;
    for (int i = 0; i < 3000; ++i) {
      std::array<double, D> pos, ghost;
      for (int d = 0; d < D; ++d) pos[d] = u(rng), ghost[d] = -0.001 * i - d;
      P.push(pos, 1000.0 + i, 0.5 * i, static_cast<sph::Kind>(i % 3), i % 7, ghost);
      for (int d = 0; d < D; ++d) P.v[d].back() = 0.25 * i + d;
      P.drho.back() = -2.0 * i;
    }
    sph::CellGrid<D> grid(dom, 0.05);
    sph::detail::OrderingScratch scratch;
    for (int round = 0; round < 4; ++round) {
      const sph::Particles<D> was = P;
      std::vector<std::uint32_t> want(P.size());
      for (std::size_t i = 0; i < want.size(); ++i) want[i] = static_cast<std::uint32_t>(i);
      auto cellOf = [&](const sph::Particles<D>& Q, std::size_t i) {
        std::array<double, D> p;
        for (int d = 0; d < D; ++d) p[d] = Q.x[d][i];
        return grid.cellOf(p);
      };
      std::stable_sort(want.begin(), want.end(), [&](std::uint32_t a, std::uint32_t b) {
        return cellOf(was, a) < cellOf(was, b);
      });
      ASSERT_TRUE(sph::detail::sortByCell(P, grid, scratch));
      std::size_t stayed = 0;
      for (std::size_t k = 0; k < P.size(); ++k) {
        const std::size_t j = want[k];
        stayed += j == k;
        ASSERT_EQ(P.id[k], was.id[j]) << threads << " threads, round " << round << ", k " << k;
        for (int d = 0; d < D; ++d) {
          ASSERT_EQ(P.x[d][k], was.x[d][j]);
          ASSERT_EQ(P.v[d][k], was.v[d][j]);
          ASSERT_EQ(P.ghost[d][k], was.ghost[d][j]);
        }
        ASSERT_EQ(P.rho[k], was.rho[j]);
        ASSERT_EQ(P.drho[k], was.drho[j]);
        ASSERT_EQ(P.mass[k], was.mass[j]);
        ASSERT_EQ(P.kind[k], was.kind[j]);
        ASSERT_EQ(P.group[k], was.group[j]);
      }
      if (round > 0) {  // sorted before: most stay, some move
        EXPECT_GT(stayed, P.size() / 4) << round;
        EXPECT_LT(stayed, P.size()) << round;
      }
      for (std::size_t k = 0; k < P.size(); k += 100)  // a few change cells
        for (int d = 0; d < D; ++d)
          P.x[d][k] = std::clamp(P.x[d][k] + 0.1 * (u(rng) - 0.5), 0.0, 0.999);
    }
  }
  omp_set_num_threads(before);
}
TEST(Ordering, SortByCellMovesEveryFieldWithItsParticle2D) { sortByCellMovesEveryField<2>(5); }
TEST(Ordering, SortByCellMovesEveryFieldWithItsParticle3D) { sortByCellMovesEveryField<3>(6); }

}  // namespace

// The sort's parallel path (particles nearly sorted by cell, as from the
// last step) gives the same order, cell starts and active cells as a stable
// sort by cell, at 1, 2 and 3 threads; the first, unsorted call takes the
// serial path and must agree too.
template <int D>
void parallelSortIsStable(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t n = 4000;
  sph::Box dom;
  for (int d = 0; d < D; ++d) {
    dom.min[d] = 0.0;
    dom.max[d] = 1.0;
  }
  std::array<std::vector<double>, D> x;
  for (int d = 0; d < D; ++d) {
    x[d].resize(n);
    for (auto& v : x[d]) v = u(rng);
  }
  const int before = omp_get_max_threads();
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    sph::CellGrid<D> grid(dom, 0.05);
    std::vector<std::uint32_t> order;
    for (int round = 0; round < 3; ++round) {
      // Each round: sorted by the last round's order, then a few moved.
      auto cellOf = [&](std::size_t i) {
        std::array<double, D> p;
        for (int d = 0; d < D; ++d) p[d] = x[d][i];
        return grid.cellOf(p);
      };
      std::vector<std::uint32_t> want(n);
      for (std::size_t i = 0; i < n; ++i) want[i] = static_cast<std::uint32_t>(i);
      std::stable_sort(want.begin(), want.end(),
                       [&](std::uint32_t a, std::uint32_t b) { return cellOf(a) < cellOf(b); });
      ASSERT_TRUE(grid.sort(x, order));
      ASSERT_EQ(order, want) << threads << " threads, round " << round;
      std::vector<std::uint32_t> active;
      for (std::size_t k = 0; k < n; ++k)
        if (active.empty() || active.back() != cellOf(order[k]))
          active.push_back(static_cast<std::uint32_t>(cellOf(order[k])));
      ASSERT_EQ(grid.activeCells(), active);
      for (std::size_t k = 0; k < n; ++k) ASSERT_LE(grid.cellStart(cellOf(order[k])), k);
      ASSERT_EQ(grid.cellStart(grid.cellCount()), n);
      for (int d = 0; d < D; ++d) {  // apply the order, then move one in 20
        std::vector<double> s(n);
        for (std::size_t k = 0; k < n; ++k) s[k] = x[d][order[k]];
        x[d].swap(s);
        for (std::size_t k = 0; k < n; k += 20)
          x[d][k] = std::clamp(x[d][k] + 0.08 * (u(rng) - 0.5), 0.0, 0.999);
      }
    }
  }
  omp_set_num_threads(before);
}
// A particle outside the domain (or at NaN): the sort says so and leaves the
// cells of the last sort as they were, at one thread and at two.
TEST(CellGrid, SortRefusesAParticleOutside) {
  sph::Box dom;
  dom.min = {0.0, 0.0, 0.0};
  dom.max = {1.0, 1.0, 0.0};
  sph::CellGrid<2> grid(dom, 0.1);
  std::array<std::vector<double>, 2> x;
  for (int k = 0; k < 200; ++k) {
    x[0].push_back(0.005 * k);
    x[1].push_back(0.5);
  }
  std::vector<std::uint32_t> order;
  ASSERT_TRUE(grid.sort(x, order));
  const std::vector<std::uint32_t> starts = grid.starts(), active = grid.activeCells();
  const int before = omp_get_max_threads();
  for (int threads : {1, 2})
    for (double bad : {-0.01, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
      omp_set_num_threads(threads);
      auto y = x;
      y[1][150] = bad;
      EXPECT_FALSE(grid.sort(y, order)) << threads << " threads, y = " << bad;
      EXPECT_EQ(grid.starts(), starts);
      EXPECT_EQ(grid.activeCells(), active);
    }
  omp_set_num_threads(before);
}

TEST(CellGrid, ParallelSortIsStable2D) { parallelSortIsStable<2>(3); }
TEST(CellGrid, ParallelSortIsStable3D) { parallelSortIsStable<3>(4); }
