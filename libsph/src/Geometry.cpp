#include <algorithm>
#include <cmath>
#include <limits>
#include <sph/Error.hpp>
#include <sph/Geometry.hpp>

namespace sph {

long latticeSites(double lo, double hi, double dp) {
  return std::max(1L, std::lround((hi - lo) / dp));
}

namespace {

long sites(double lo, double hi, double dp) { return latticeSites(lo, hi, dp); }

template <int D>
bool inside(const Box& b, const std::array<double, D>& p) {
  for (int d = 0; d < D; ++d)
    if (p[d] < b.min[d] || p[d] > b.max[d]) return false;
  return true;
}

/// Calls f(pos, idx) for every site min + (i + 1/2) dp with i in [lo, hi)
/// per axis, where lo/hi are site indices relative to the box.
template <int D, class F>
void lattice(const Box& b, double dp, const std::array<long, D>& lo, const std::array<long, D>& hi,
             F&& f) {
  std::array<long, D> i = lo;
  while (true) {
    std::array<double, D> pos;
    for (int d = 0; d < D; ++d) pos[d] = b.min[d] + (static_cast<double>(i[d]) + 0.5) * dp;
    f(pos, i);
    int d = 0;
    for (; d < D; ++d) {
      if (++i[d] < hi[d]) break;
      i[d] = lo[d];
    }
    if (d == D) return;
  }
}

template <int D>
std::array<long, D> siteCounts(const Box& b, double dp) {
  std::array<long, D> n;
  for (int d = 0; d < D; ++d) n[d] = sites(b.min[d], b.max[d], dp);
  return n;
}

/// The outer box of a tank (inner box grown by its wall layers).
Box tankOuter(const WallSpec& w, double dp, int dim) {
  Box o = w.box;
  for (int d = 0; d < dim; ++d) {
    o.min[d] -= w.layers * dp;
    o.max[d] += w.layers * dp;
  }
  return o;
}

/// mDBC ghost offset of a tank-wall particle outside the wetted box: twice
/// the vector to the nearest point of the box (a corner particle mirrors
/// through the corner).
template <int D>
std::array<double, D> ghostOutside(const Box& b, const std::array<double, D>& pos) {
  std::array<double, D> g;
  for (int d = 0; d < D; ++d) g[d] = 2.0 * (std::clamp(pos[d], b.min[d], b.max[d]) - pos[d]);
  return g;
}

}  // namespace

/// mDBC ghost offset of a particle inside a solid box: twice the vector to
/// the nearest face.
template <int D>
std::array<double, D> ghostInsideBox(const Box& b, const std::array<double, D>& pos) {
  std::array<double, D> g{};
  int best = 0;
  double dist = std::numeric_limits<double>::infinity(), sign = 1.0;
  for (int d = 0; d < D; ++d) {
    if (pos[d] - b.min[d] < dist) {
      dist = pos[d] - b.min[d];
      best = d;
      sign = -1.0;
    }
    if (b.max[d] - pos[d] < dist) {
      dist = b.max[d] - pos[d];
      best = d;
      sign = 1.0;
    }
  }
  g[best] = 2.0 * sign * dist;
  return g;
}

template <int D>
double boundaryRestDensity(const CaseParams& p, const Murnaghan& eos,
                           const std::array<double, D>& pos) {
  const double dp = p.numerics.spacing;
  const double g = std::abs(p.gravityVector()[D - 1]);
  // Hydrostatic below the highest fluid top whose block lies over the
  // particle (within the kernel support), never below rho0.
  const double reach = 2.0 * p.numerics.h_factor * dp;
  double top = -std::numeric_limits<double>::infinity();
  for (const auto& fb : p.fluid_blocks) {
    bool over = true;
    for (int d = 0; d < D - 1; ++d)
      over = over && pos[d] >= fb.box.min[d] - reach && pos[d] <= fb.box.max[d] + reach;
    if (over) top = std::max(top, fb.box.max[D - 1]);
  }
  if (!(top > pos[D - 1])) return eos.rho0;
  return std::max(eos.rho0, eos.density(eos.rho0 * g * (top - pos[D - 1])));
}

template <int D>
Particles<D> buildParticles(const CaseParams& p, const Murnaghan& eos) {
  const double dp = p.numerics.spacing;
  const double vol = D == 2 ? dp * dp : dp * dp * dp;
  const double mass = eos.rho0 * vol;
  const double g = std::abs(p.gravityVector()[D - 1]);
  if (p.fluid_blocks.empty()) throw Error("the case needs at least one fluid_block");
  Particles<D> P;

  // Is a fluid site taken by a wall or gate?
  auto blocked = [&](const std::array<double, D>& pos) {
    for (const auto& w : p.walls) {
      if (w.shape == WallSpec::Shape::Block) {
        if (inside<D>(w.box, pos)) return true;
      } else if (inside<D>(tankOuter(w, dp, D), pos) && !inside<D>(w.box, pos)) {
        return true;
      }
    }
    for (const auto& gt : p.gates)
      if (inside<D>(gt.box, pos)) return true;
    return false;
  };

  for (const auto& fb : p.fluid_blocks) {
    const double top = fb.box.max[D - 1];
    std::array<long, D> lo{}, hi = siteCounts<D>(fb.box, dp);
    lattice<D>(fb.box, dp, lo, hi, [&](const std::array<double, D>& pos, const auto&) {
      if (blocked(pos)) return;
      const double rho = fb.hydrostatic ? eos.density(eos.rho0 * g * (top - pos[D - 1])) : eos.rho0;
      P.push(pos, rho, mass, Kind::Fluid);
    });
  }
  const std::size_t nfluid = P.size();
  if (nfluid == 0)
    throw Error("fluid_block: the blocks hold no fluid particle (all inside walls?)");

  auto wallDensity = [&](const std::array<double, D>& pos) {
    return boundaryRestDensity<D>(p, eos, pos);
  };

  for (std::size_t k = 0; k < p.walls.size(); ++k) {
    const WallSpec& w = p.walls[k];
    const auto n = siteCounts<D>(w.box, dp);
    const long L = w.layers;
    const std::int32_t group = w.name.empty() ? -1 : loadedWallGroup(k);
    if (w.shape == WallSpec::Shape::Tank) {
      std::array<long, D> lo, hi;
      for (int d = 0; d < D; ++d) {
        lo[d] = -L;
        hi[d] = n[d] + L;
      }
      if (w.open_top) hi[D - 1] = n[D - 1];
      lattice<D>(w.box, dp, lo, hi, [&](const std::array<double, D>& pos, const auto& i) {
        bool out = false;
        for (int d = 0; d < D; ++d) out = out || i[d] < 0 || i[d] >= n[d];
        if (out)
          P.push(pos, wallDensity(pos), mass, Kind::Wall, group, ghostOutside<D>(w.box, pos));
      });
    } else {
      std::array<long, D> lo{};
      lattice<D>(w.box, dp, lo, n, [&](const std::array<double, D>& pos, const auto& i) {
        bool shell = false;
        for (int d = 0; d < D; ++d) shell = shell || i[d] < L || i[d] >= n[d] - L;
        if (shell)
          P.push(pos, wallDensity(pos), mass, Kind::Wall, group, ghostInsideBox<D>(w.box, pos));
      });
    }
  }
  for (std::size_t k = 0; k < p.gates.size(); ++k) {
    const auto& gt = p.gates[k];
    if (gt.motion == GateSpec::Motion::Remove) continue;  // gone at t = 0
    std::array<long, D> lo{};
    lattice<D>(gt.box, dp, lo, siteCounts<D>(gt.box, dp),
               [&](const std::array<double, D>& pos, const auto&) {
                 P.push(pos, wallDensity(pos), mass, Kind::Wall, static_cast<std::int32_t>(k),
                        ghostInsideBox<D>(gt.box, pos));
               });
  }
  return P;
}

template <int D>
Box defaultDomain(const Particles<D>& P, double h) {
  Box b;
  for (int d = 0; d < D; ++d) {
    const auto [mn, mx] = std::minmax_element(P.x[d].begin(), P.x[d].end());
    b.min[d] = *mn - 2.0 * h;
    b.max[d] = *mx + 2.0 * h;
  }
  b.max[D - 1] += b.max[D - 1] - b.min[D - 1];
  return b;
}

template Particles<2> buildParticles<2>(const CaseParams&, const Murnaghan&);
template double boundaryRestDensity<2>(const CaseParams&, const Murnaghan&,
                                       const std::array<double, 2>&);
template double boundaryRestDensity<3>(const CaseParams&, const Murnaghan&,
                                       const std::array<double, 3>&);
template Particles<3> buildParticles<3>(const CaseParams&, const Murnaghan&);
template Box defaultDomain<2>(const Particles<2>&, double);
template Box defaultDomain<3>(const Particles<3>&, double);
template std::array<double, 2> ghostInsideBox<2>(const Box&, const std::array<double, 2>&);
template std::array<double, 3> ghostInsideBox<3>(const Box&, const std::array<double, 3>&);

std::vector<WallFace> wallFaces(const CaseParams& p) {
  std::vector<WallFace> faces;
  const int D = p.dimension;
  const double dp = p.numerics.spacing;
  for (std::size_t k = 0; k < p.walls.size(); ++k) {
    const WallSpec& w = p.walls[k];
    const bool tank = w.shape == WallSpec::Shape::Tank;
    // The box as the lattice fills it (siteCounts): min + n dp.
    std::array<double, 3> hi = w.box.max;
    if (dp > 0.0)
      for (int a = 0; a < D; ++a)
        hi[a] = w.box.min[a] + static_cast<double>(sites(w.box.min[a], w.box.max[a], dp)) * dp;
    for (int a = 0; a < D; ++a)
      for (int side = 0; side < 2; ++side) {
        if (tank && w.open_top && a == D - 1 && side == 1) continue;  // no lid
        WallFace f;
        f.wall = k;
        f.axis = a;
        f.plane = side == 0 ? w.box.min[a] : hi[a];
        f.nominal = side == 0 ? w.box.min[a] : w.box.max[a];
        // A tank holds the fluid inside its box, a block outside.
        f.normal = (side == 0) == tank ? 1.0 : -1.0;
        f.lo = w.box.min;
        f.hi = hi;
        faces.push_back(f);
      }
  }
  return faces;
}

std::optional<WallFace> wallFaceAt(const CaseParams& p, const std::array<double, 3>& x,
                                   double reach) {
  constexpr double tol = 1e-9;  // [m]: on the face
  std::optional<WallFace> best;
  double bestDist = 0.0;
  for (const WallFace& f : wallFaces(p)) {
    const double s = f.distance(x);
    const bool onNominal = std::abs(x[f.axis] - f.nominal) <= tol;
    if ((s < -tol && !onNominal) || s > reach || !f.spans(x, p.dimension, tol)) continue;
    if (!best || s < bestDist) best = f, bestDist = s;
  }
  return best;
}

}  // namespace sph
