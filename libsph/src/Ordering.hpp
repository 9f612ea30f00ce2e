#pragma once
/// \file Ordering.hpp
/// Particle ordering: particles leave the set when they leave the domain's
/// grid, and the rest are kept sorted by cell (the pair loops read each
/// cell's particles as one contiguous run).
#include <array>
#include <cstdint>
#include <sph/NeighborGrid.hpp>
#include <sph/Particles.hpp>
#include <sph/Simulation.hpp>
#include <vector>

namespace sph::detail {

/// Scratch arrays the ordering reuses between steps.
struct OrderingScratch {
  std::vector<std::uint32_t> order;
  std::vector<double> f64;  // also carries the 64-bit integers, bit for bit
  std::vector<std::int32_t> i32;
  /// The runs [first, last) of indices k with order[k] != k (sortByCell()),
  /// per thread, then all of them.
  std::vector<std::vector<std::array<std::uint32_t, 2>>> threadRuns;
  std::vector<std::array<std::uint32_t, 2>> runs;
  std::size_t bytes() const {
    std::size_t b = order.capacity() * 4 + f64.capacity() * 8 + i32.capacity() * 4;
    for (const auto& r : threadRuns) b += r.capacity() * 8;
    return b + runs.capacity() * 8;
  }
};

/// Removes the particles outside the grid, keeping the others in their
/// order, and counts them in `dep` by kind and by the face of `domain`
/// each left through (fluid through a face of `outflow` is outflow, not
/// lost), recording the last one lost (at time t). A serial pass: the step
/// calls it only when sortByCell() has found a particle outside.
template <int D>
void removeOutside(Particles<D>& P, const CellGrid<D>& grid, OrderingScratch& s, const Box& domain,
                   const std::vector<DomainFace>& outflow, Departures& dep, double t);

/// Sorts every field of the particles by cell (the grid's counting sort;
/// stable, so equal cells keep their order), except the accelerations,
/// which the rate evaluation that follows every sort sets. Only the runs
/// of particles whose index changes are moved (most keep theirs from one
/// step to the next). The double scratch s.f64 is left with one entry per
/// particle. Returns false,
/// changing nothing, if a particle is outside the grid (removeOutside()).
template <int D>
[[nodiscard]] bool sortByCell(Particles<D>& P, CellGrid<D>& grid, OrderingScratch& s);

}  // namespace sph::detail
