/// \file SimulationState.cpp
/// The simulation's state as named arrays (a checkpoint's): every particle
/// field by its name, the counters and the clocks, and back with every
/// entry checked.
#include <limits>
#include <sph/Error.hpp>
#include <sph/Simulation.hpp>
#include <string>
#include <type_traits>

namespace sph {

namespace {
constexpr std::int32_t kFluidKind = static_cast<std::int32_t>(Kind::Fluid);
constexpr std::int32_t kStructureKind = static_cast<std::int32_t>(Kind::Structure);
}  // namespace

const char* departureFaceName(int face) {
  static const char* const names[] = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
  return face >= 0 && face < 6 ? names[face] : "a non-finite position";
}

template <int D>
void Simulation<D>::saveState(StateArrays& out) const {
  requirePhase(Phase::Ready, "saveState");
  out = StateArrays{};
  pts_.forEachNamedField([&](const char* name, const auto& f) {
    using T = typename std::decay_t<decltype(f)>::value_type;
    if constexpr (std::is_same_v<T, double>)
      out.reals[name] = f;
    else
      out.ints[name].assign(f.begin(), f.end());
  });
  for (int d = 0; d < D; ++d) {
    out.reals["force_pressure" + std::to_string(d)] = fpress_[d];
    out.reals["force_viscous" + std::to_string(d)] = fvisc_[d];
  }
  auto count = [](std::size_t n) { return static_cast<std::int64_t>(n); };
  out.ints["counters"] = {nsteps_, count(dep_.lost_fluid), count(dep_.lost_boundary),
                          count(penetrations_)};
  std::vector<std::int64_t>& dep = out.ints["departures"];
  dep = {count(dep_.outflow_fluid), count(dep_.lost_structure)};
  for (std::size_t c : dep_.lost_by_face) dep.push_back(count(c));
  for (std::size_t c : dep_.outflow_by_face) dep.push_back(count(c));
  out.reals["clock"] = {t_,          limits_.sound, limits_.force, limits_.viscous,
                        limits_.cap, gap_,          closest_,      closestTime_};
  out.reals["outflow_mass"] = {dep_.outflow_mass};
}

template <int D>
void Simulation<D>::restoreState(const StateArrays& in) {
  requirePhase(Phase::Ready, "restoreState");
  auto reals = [&](const std::string& name) -> const std::vector<double>& {
    const auto it = in.reals.find(name);
    if (it == in.reals.end()) throw Error("the fluid's state has no entry '" + name + "'");
    return it->second;
  };
  auto ints = [&](const std::string& name) -> const std::vector<std::int64_t>& {
    const auto it = in.ints.find(name);
    if (it == in.ints.end()) throw Error("the fluid's state has no entry '" + name + "'");
    return it->second;
  };
  auto sized = [](const std::string& name, std::size_t got, std::size_t want) {
    if (got != want)
      throw Error("the fluid's state entry '" + name + "' has " + std::to_string(got) +
                  " values, not " + std::to_string(want));
  };
  State st;
  Particles<D>& P = st.particles;
  const std::size_t n = reals("rho").size();
  P.forEachNamedField([&](const char* name, auto& f) {
    using T = typename std::decay_t<decltype(f)>::value_type;
    if constexpr (std::is_same_v<T, double>) {
      const std::vector<double>& v = reals(name);
      sized(name, v.size(), n);
      f = v;
    } else {
      const std::vector<std::int64_t>& v = ints(name);
      sized(name, v.size(), n);
      f.resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        if constexpr (!std::is_same_v<T, std::int64_t>)
          if (v[i] < std::numeric_limits<T>::min() || v[i] > std::numeric_limits<T>::max())
            throw Error(std::string("the fluid's state entry '") + name + "' holds " +
                        std::to_string(v[i]) + ", beyond its type");
        f[i] = static_cast<T>(v[i]);
      }
    }
  });
  for (int d = 0; d < D; ++d) {
    // One per particle, or none when no particle is a structure's.
    for (auto [name, f] :
         {std::pair{"force_pressure", &st.fpress[d]}, std::pair{"force_viscous", &st.fvisc[d]}}) {
      const std::string key = name + std::to_string(d);
      const std::vector<double>& v = reals(key);
      if (!v.empty()) sized(key, v.size(), n);
      *f = v;
    }
  }
  const std::int64_t gates = static_cast<std::int64_t>(params_.gates.size());
  auto namedWall = [&](std::int32_t g) {
    const std::int64_t w = loadedWallOf(g);
    return w >= 0 && w < static_cast<std::int64_t>(params_.walls.size()) &&
           !params_.walls[static_cast<std::size_t>(w)].name.empty();
  };
  bool structures = false;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t k = P.kind[i], g = P.group[i];
    const bool ok =
        (k == kFluidKind && g == -1) ||
        (k == static_cast<std::int32_t>(Kind::Wall) && ((g >= -1 && g < gates) || namedWall(g))) ||
        (k == kStructureKind && g >= 0);
    if (!ok)
      throw Error("the fluid's state: particle " + std::to_string(i) + " has kind " +
                  std::to_string(k) + " and group " + std::to_string(g) + ", not one of this case");
    if (P.id[i] < 0)
      throw Error("the fluid's state: particle " + std::to_string(i) + " has id " +
                  std::to_string(P.id[i]));
    structures = structures || P.isLoaded(i);
  }
  if (structures && st.fpress[0].empty())
    throw Error("the fluid's state has structure particles but no forces on them");
  for (int d = 0; d < D; ++d)
    for (double x : P.x[d])
      if (!std::isfinite(x)) throw Error("the fluid's state: a particle position is not finite");
  // The grid the particles are sorted on: a step ends with them sorted by
  // cell, so the (stable) sort must leave them in their order.
  st.grid = grid_;
  std::array<double, D> pos{};
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < D; ++d) pos[d] = P.x[d][i];
    if (st.grid.cellOf(pos) < 0)
      throw Error("the fluid's state: a particle outside this case's domain");
  }
  std::vector<std::uint32_t> order;
  if (!st.grid.sort(P.x, order))  // checked above
    throw Error("the fluid's state: a particle outside this case's domain");
  for (std::size_t i = 0; i < order.size(); ++i)
    if (order[i] != i) throw Error("the fluid's state: its particles are not sorted by cell");
  const std::vector<std::int64_t>& c = ints("counters");
  sized("counters", c.size(), 4);
  for (std::int64_t x : c)
    if (x < 0) throw Error("the fluid's state: a negative counter");
  st.steps = c[0];
  st.departures.lost_fluid = static_cast<std::size_t>(c[1]);
  st.departures.lost_boundary = static_cast<std::size_t>(c[2]);
  st.penetrations = static_cast<std::size_t>(c[3]);
  if (in.ints.count("departures")) {  // (checkpoints before outflow faces have none)
    const std::vector<std::int64_t>& dep = ints("departures");
    sized("departures", dep.size(), 15);
    for (std::int64_t x : dep)
      if (x < 0) throw Error("the fluid's state: a negative counter");
    st.departures.outflow_fluid = static_cast<std::size_t>(dep[0]);
    st.departures.lost_structure = static_cast<std::size_t>(dep[1]);
    for (std::size_t f = 0; f < 7; ++f)
      st.departures.lost_by_face[f] = static_cast<std::size_t>(dep[2 + f]);
    for (std::size_t f = 0; f < 6; ++f)
      st.departures.outflow_by_face[f] = static_cast<std::size_t>(dep[9 + f]);
    const std::vector<double>& m = reals("outflow_mass");
    sized("outflow_mass", m.size(), 1);
    st.departures.outflow_mass = m[0];
  }
  const std::vector<double>& t = reals("clock");
  sized("clock", t.size(), 8);
  st.t = t[0];
  st.limits.sound = t[1];
  st.limits.force = t[2];
  st.limits.viscous = t[3];
  st.limits.cap = t[4];
  st.gap = t[5];
  st.closest = t[6];
  st.closest_time = t[7];
  restoreState(st);
}

template void Simulation<2>::saveState(StateArrays&) const;
template void Simulation<3>::saveState(StateArrays&) const;
template void Simulation<2>::restoreState(const StateArrays&);
template void Simulation<3>::restoreState(const StateArrays&);

}  // namespace sph
