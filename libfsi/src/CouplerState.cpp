/// \file CouplerState.cpp
/// The coupled problem's checkpoint and resume (Coupler::checkpoint,
/// Coupler::resume): the fluid's state is libsph's to list
/// (Simulation::saveState), each structure's its own (saveState), the
/// coupler's the relaxation and the sub-cycling windows.
#include <cmath>
#include <fsi/Coupler.hpp>
#include <fsi/Error.hpp>
#include <fsi/StateBag.hpp>
#include <string>

#include "Relaxation.hpp"

namespace fsi {

namespace {

std::vector<double> flat(const std::vector<Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const Vec3& x : v) out.insert(out.end(), x.begin(), x.end());
  return out;
}

std::vector<Vec3> unflat(const StateBag& bag, const std::string& name, std::size_t n) {
  const std::vector<double>& f = bag.real(name, 3 * n);
  std::vector<Vec3> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = {f[3 * i], f[3 * i + 1], f[3 * i + 2]};
  return out;
}

void putInterface(StateBag& bag, const std::string& p, const InterfaceState& s) {
  bag.put(p + "position", flat(s.position));
  bag.put(p + "velocity", flat(s.velocity));
  bag.put(p + "ghost", flat(s.ghost));
}

InterfaceState getInterface(const StateBag& bag, const std::string& p) {
  const std::size_t n = bag.real(p + "position").size() / 3;
  return {unflat(bag, p + "position", n), unflat(bag, p + "velocity", n),
          unflat(bag, p + "ghost", n)};
}

std::vector<std::int64_t> ints(const std::vector<std::size_t>& v) { return {v.begin(), v.end()}; }

}  // namespace

template <int D>
void Coupler<D>::checkpoint(StateBag& bag) const {
  // The fluid's state is libsph's to list (every particle field by name).
  sph::StateArrays fluid;
  sim_->saveState(fluid);
  for (auto& [name, v] : fluid.reals) bag.put("fluid/" + name, std::move(v));
  for (auto& [name, v] : fluid.ints) bag.putInts("fluid/" + name, std::move(v));
  bag.putInt("coupler/structures", static_cast<std::int64_t>(structures_.size()));
  std::string names;
  for (std::size_t k = 0; k < structures_.size(); ++k) {
    names += structures_[k]->name() + "\n";
    bag.put("structure/" + std::to_string(k), structures_[k]->saveState());
  }
  bag.putText("coupler/structure_names", names);
  bag.putReal("coupler/aitken_factor", fixedPoint_->omega);
  detail::saveReuse(fixedPoint_->iqn, bag, "coupler/iqn/");
  for (std::size_t k = 0; k < windows_.size(); ++k) {
    const Window& w = windows_[k];
    if (w.every == 1) continue;
    const std::string p = "coupler/window/" + std::to_string(k) + "/";
    bag.put(p + "times", {w.t0, w.t1, w.span});
    putInterface(bag, p + "s0/", w.s0);
    putInterface(bag, p + "s1/", w.s1);
    bag.put(p + "impulse_pressure", flat(w.impulseP));
    bag.put(p + "impulse_viscous", flat(w.impulseV));
    bag.put(p + "position", flat(w.position));
    bag.putInts(p + "applied/point", ints(w.applied.point));
    bag.put(p + "applied/position", flat(w.applied.position));
    bag.put(p + "applied/pressure", flat(w.applied.pressure));
    bag.put(p + "applied/viscous", flat(w.applied.viscous));
  }
}

template <int D>
void Coupler<D>::resume(const StateBag& bag) {
  std::string names;
  for (const auto& s : structures_) names += s->name() + "\n";
  if (bag.int1("coupler/structures") != static_cast<std::int64_t>(structures_.size()) ||
      bag.text("coupler/structure_names") != names)
    throw Error(bag.source + ": its structures are not this case's", Error::Kind::Input);
  sph::StateArrays fluid;
  for (const auto& [name, v] : bag.reals)
    if (name.rfind("fluid/", 0) == 0) fluid.reals[name.substr(6)] = v;
  for (const auto& [name, v] : bag.ints)
    if (name.rfind("fluid/", 0) == 0) fluid.ints[name.substr(6)] = v;
  // The structure particles must be this case's structures' (each id one
  // of its structure's points): placeState() indexes by both.
  {
    const auto& kind = bag.integers("fluid/kind");
    const auto& group = bag.integers("fluid/group", kind.size());
    const auto& id = bag.integers("fluid/id", kind.size());
    for (std::size_t i = 0; i < kind.size(); ++i) {
      if (kind[i] != static_cast<std::int64_t>(sph::Kind::Structure)) {
        if (id[i] < 0 || static_cast<std::size_t>(id[i]) >= pointById_.size())
          throw Error(bag.source + ": a particle id out of this case's range", Error::Kind::Input);
        continue;
      }
      const std::int64_t g = group[i];
      if (g < 0 || static_cast<std::size_t>(g) >= structures_.size())
        throw Error(bag.source + ": a structure particle of structure " + std::to_string(g) +
                        "; this case has " + std::to_string(structures_.size()),
                    Error::Kind::Input);
      const std::size_t k = static_cast<std::size_t>(g),
                        n = structures_[k]->referencePoints().size();
      if (id[i] < static_cast<std::int64_t>(firstId_[k]) ||
          id[i] >= static_cast<std::int64_t>(firstId_[k] + n))
        throw Error(bag.source + ": a particle of structure '" + structures_[k]->name() +
                        "' that is not one of its " + std::to_string(n) +
                        " points in this case (a changed layers, spacing or mesh?)",
                    Error::Kind::Input);
    }
  }
  try {
    sim_->restoreState(fluid);
  } catch (const sph::Error& e) {
    throw Error(bag.source + ": " + e.what(), Error::Kind::Input);
  }
  for (std::size_t k = 0; k < structures_.size(); ++k)
    structures_[k]->restoreState(bag.real("structure/" + std::to_string(k)));
  fixedPoint_->omega = bag.real1("coupler/aitken_factor");
  detail::loadReuse(fixedPoint_->iqn, bag, "coupler/iqn/");
  collectLoads();
  for (std::size_t k = 0; k < structures_.size(); ++k) {
    Window& w = windows_[k];
    if (w.every == 1) {
      structures_[k]->setLoads(exchange_[k]);  // as the last step left them
      continue;
    }
    const std::string p = "coupler/window/" + std::to_string(k) + "/";
    const auto& times = bag.real(p + "times", 3);
    w.t0 = times[0];
    w.t1 = times[1];
    w.span = times[2];
    w.s0 = getInterface(bag, p + "s0/");
    w.s1 = getInterface(bag, p + "s1/");
    const std::size_t np = w.impulseP.size();
    w.impulseP = unflat(bag, p + "impulse_pressure", np);
    w.impulseV = unflat(bag, p + "impulse_viscous", np);
    w.position = unflat(bag, p + "position", np);
    const auto& pts = bag.integers(p + "applied/point");
    w.applied.point.assign(pts.begin(), pts.end());
    w.applied.position = unflat(bag, p + "applied/position", pts.size());
    w.applied.pressure = unflat(bag, p + "applied/pressure", pts.size());
    w.applied.viscous = unflat(bag, p + "applied/viscous", pts.size());
    structures_[k]->setLoads(w.applied);
  }
}

template void Coupler<2>::checkpoint(StateBag&) const;
template void Coupler<3>::checkpoint(StateBag&) const;
template void Coupler<2>::resume(const StateBag&);
template void Coupler<3>::resume(const StateBag&);

}  // namespace fsi
