#include "RunOutputs.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <fsi/RigidStructure.hpp>
#include <fsi/SolidFrames.hpp>
#include <iterator>
#include <sph/Probes.hpp>
#include <sph/io/WriteGuard.hpp>
#include <sph/io/detail/FaultHooks.hpp>

namespace fsi::run {

namespace fs = std::filesystem;

// ---- OutputFiles ----------------------------------------------------------

std::string OutputFiles::key(const char* kind, const fs::path& path) const {
  return std::string("output/") + kind + "/" + path.lexically_relative(dir_).generic_string();
}

std::unique_ptr<sph::io::CsvWriter> OutputFiles::csv(const fs::path& path,
                                                     const std::vector<std::string>& columns) {
  auto w = resume_
               ? std::make_unique<sph::io::CsvWriter>(
                     path, columns, static_cast<std::uintmax_t>(resume_->int1(key("csv", path))))
               : std::make_unique<sph::io::CsvWriter>(path, columns);
  csv_.push_back(w.get());
  return w;
}

std::unique_ptr<LoadsH5> OutputFiles::h5(const fs::path& path,
                                         const std::vector<std::string>& columns) {
  auto w = resume_ ? std::make_unique<LoadsH5>(
                         path.string(), columns,
                         static_cast<std::uint64_t>(resume_->int1(key("h5", path))))
                   : std::make_unique<LoadsH5>(path.string(), columns);
  h5_.push_back(w.get());
  return w;
}

void OutputFiles::save(StateBag& bag) const {
  for (const sph::io::CsvWriter* w : csv_)
    bag.putInt(key("csv", w->path()), static_cast<std::int64_t>(w->bytes()));
  for (const LoadsH5* w : h5_)
    bag.putInt(key("h5", w->path()), static_cast<std::int64_t>(w->rows()));
}

void OutputFiles::truncate(const StateBag& bag) {
  for (sph::io::CsvWriter* w : csv_)
    w->truncate(static_cast<std::uintmax_t>(bag.int1(key("csv", w->path()))));
  for (LoadsH5* w : h5_) w->truncate(static_cast<std::uint64_t>(bag.int1(key("h5", w->path()))));
}

// ---- NodalOutput ----------------------------------------------------------

template <int D>
NodalOutput<D>::NodalOutput(const Coupler<D>& c, const std::vector<LoadMeshSpec>& specs, double dp)
    : c_(c), specs_(specs) {
  for (const LoadMeshSpec& s : specs) {
    const BodySpec& b = c.spec(s.body);
    loads_.emplace_back(s.mesh, c.structure(s.body).referencePoints(), dp, b.layers,
                        "load mesh '" + s.name + "'");
  }
}

template <int D>
void NodalOutput<D>::open(const fs::path& dir, OutputFiles& files) {
  for (std::size_t k = 0; k < specs_.size(); ++k) {
    std::vector<std::string> cols{"Fx", "Fy", "Fz", "Mx", "My", "Mz"};
    for (std::size_t a : loads_[k].nodes())
      for (int d = 0; d < D; ++d)
        cols.push_back(fmt::format("n{}_{}", specs_[k].mesh.ids[a], "xyz"[d]));
    const std::string base = specs_[k].name + "_nodal";
    csv_.push_back(files.csv(dir / "loads" / (base + ".csv"), cols));
    h5_.push_back(files.h5(dir / "loads" / (base + ".h5"), cols));
    // The mesh's path, which export-loads finds the history by: checked
    // like every output (a full disk is a write error, not a missing file).
    const fs::path side = dir / "loads" / (base + ".mesh");
    const std::string text = fs::absolute(specs_[k].mesh.path).lexically_normal().string() + "\n";
    sph::io::beforeWrite(side);
    errno = 0;
    std::FILE* f = std::fopen(side.string().c_str(), "w");
    if (f == nullptr) sph::io::throwWriteError(side, "cannot open it");
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    if (std::fclose(f) != 0 || !ok) sph::io::throwWriteError(side, "");
  }
}

template <int D>
void NodalOutput<D>::add(std::size_t k, double dt) {
  const std::size_t b = specs_[k].body;
  loads_[k].add(c_.interfaceLoads(b), c_.loads(b), c_.body(b).orientation(), dt);
}

template <int D>
void NodalOutput<D>::accumulate(double dt) {
  for (std::size_t k = 0; k < specs_.size(); ++k) add(k, dt);
}

// One row per sample: the mean over the interval since the last, stamped at
// its middle, like the body's loads file (the first row, t = 0, the initial
// loads).
template <int D>
void NodalOutput<D>::sample() {
  for (std::size_t k = 0; k < specs_.size(); ++k) {
    NodalLoads& L = loads_[k];
    double t = c_.time() - 0.5 * L.span();
    if (!(L.span() > 0.0)) {  // the initial loads (this mesh's only)
      add(k, 1.0);
      t = c_.time();
    }
    std::vector<double> nodal;
    std::array<double, 6> total{};
    L.mean(nodal, total);
    L.reset();
    std::vector<double> row(total.begin(), total.end());
    row.insert(row.end(), nodal.begin(), nodal.end());
    if (k < csv_.size()) {
      csv_[k]->row(t, row);
      h5_[k]->append(t, row);
    }
  }
}

template <int D>
void NodalOutput<D>::save(StateBag& bag) const {
  for (std::size_t k = 0; k < loads_.size(); ++k)
    bag.put("run/nodal_sums/" + std::to_string(k), loads_[k].sums());
}

template <int D>
void NodalOutput<D>::restore(const StateBag& bag) {
  for (std::size_t k = 0; k < loads_.size(); ++k)
    loads_[k].setSums(bag.real("run/nodal_sums/" + std::to_string(k)));
}

// ---- RunOutputs -----------------------------------------------------------

template <int D>
RunOutputs<D>::RunOutputs(const Coupler<D>& c, const sph::CaseParams& fluid, NodalOutput<D>& nodal,
                          const fs::path& dir, const StateBag* resume)
    : c_(c), fluid_(fluid), nodal_(nodal), files_(dir, resume) {
  if (resume)
    frames_.emplace(dir, fluid.name, sph::io::FrameWriter::Continue{});
  else
    frames_.emplace(dir, fluid.name);
  const std::vector<std::string> names = sph::probeColumns(fluid);
  if (!names.empty()) probes_ = files_.csv(dir / "probes.csv", names);
  std::vector<std::string> sensorCols;
  for (std::size_t k = 0; k < fluid.probes.size(); ++k) {
    const sph::ProbeSpec& pr = fluid.probes[k];
    if (!sph::isSensor(pr)) continue;
    sensorProbe_.push_back(k);
    sensor_.emplace_back(pr.filter_cutoff);
    sensorCols.push_back(pr.name + "_mean");
    sensorCols.push_back(pr.name + "_max");
  }
  if (!sensorCols.empty()) sensors_ = files_.csv(dir / "sensors.csv", sensorCols);
  std::vector<std::string> diag{"dt",         "kinetic_energy", "fluid_mass",   "max_speed",
                                "lost_fluid", "lost_boundary",  "boundary_gap", "penetrations"};
  if (!fluid.outflow.empty()) diag.push_back("outflow_fluid");  // a case with outflow faces
  diagnostics_ = files_.csv(dir / "diagnostics.csv", diag);
  openBodies(dir);
  openSolids(dir);
  nodal_.open(dir, files_);
}

// Per structure: loads/<name>.csv (force and moment on it, N and N m, world
// frame, moment about its load reference; totals, then the pressure and
// viscous parts; the same in loads/<name>.h5) and, for a rigid body,
// loads/<name>_motion.csv (its state). A loads row is the time average over
// the steps since the previous row (LoadsAverage), stamped at the middle of
// that interval; the first row (t = 0) is the initial load. The motion rows
// are the state at the sample time.
template <int D>
void RunOutputs<D>::openBodies(const fs::path& dir) {
  for (std::size_t w = 0; w < fluid_.walls.size(); ++w)
    if (!fluid_.walls[w].name.empty()) namedWall_.push_back(w);
  if (c_.structureCount() + namedWall_.size() == 0) return;
  fs::create_directories(dir / "loads");
  std::vector<std::string> cols;
  for (const char* suffix : {"", "_pressure", "_viscous"})
    for (const char* q : {"Fx", "Fy", "Fz", "Mx", "My", "Mz"})
      cols.push_back(std::string(q) + suffix);
  const std::vector<std::string> motion{"x",  "y",  "z",  "qw", "qx", "qy", "qz",
                                        "vx", "vy", "vz", "wx", "wy", "wz"};
  for (std::size_t k = 0; k < c_.structureCount(); ++k) {
    const std::string& name = c_.structure(k).name();
    loads_.push_back(files_.csv(dir / "loads" / (name + ".csv"), cols));
    h5_.push_back(files_.h5(dir / "loads" / (name + ".h5"), cols));
    if (k < c_.bodyCount())
      motion_.push_back(files_.csv(dir / "loads" / (name + "_motion.csv"), motion));
  }
  for (std::size_t w : namedWall_) {
    const std::string& name = fluid_.walls[w].name;
    loads_.push_back(files_.csv(dir / "loads" / (name + ".csv"), cols));
    h5_.push_back(files_.h5(dir / "loads" / (name + ".h5"), cols));
  }
  average_.resize(loads_.size());
}

// A named wall's loads: the fluid's forces on its particles (the pair sums
// the evaluation kept for them, sph::Particles::isLoaded) summed, and their
// moment about the centre of the wall's box.
template <int D>
BodyLoads RunOutputs<D>::loadsOf(std::size_t k) const {
  if (k < c_.structureCount()) return c_.loads(k);
  const std::size_t w = namedWall_[k - c_.structureCount()];
  const sph::Box& box = fluid_.walls[w].box;
  const std::int32_t group = sph::loadedWallGroup(w);
  const sph::Simulation<D>& sim = c_.fluid();
  const auto& P = sim.particles();
  const auto& fp = sim.structurePressureForce();
  const auto& fv = sim.structureViscousForce();
  BodyLoads L;
  if (!fp[0].empty())
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (P.group[i] != group || P.kind[i] != static_cast<std::int32_t>(sph::Kind::Wall)) continue;
      Vec3 r{}, a{}, b{};
      for (int d = 0; d < D; ++d) {
        r[d] = P.x[d][i] - 0.5 * (box.min[d] + box.max[d]);
        a[d] = fp[d][i];
        b[d] = fv[d][i];
      }
      addLoad(r, a, L.force_pressure, L.moment_pressure);
      addLoad(r, b, L.force_viscous, L.moment_viscous);
    }
  for (int d = 0; d < 3; ++d) {
    L.force[d] = L.force_pressure[d] + L.force_viscous[d];
    L.moment[d] = L.moment_pressure[d] + L.moment_viscous[d];
  }
  return L;
}

// Per elastic solid: solids/<name>.csv (its kinetic and strain energy, and
// each probe's displacement and velocity, at the sample time).
template <int D>
void RunOutputs<D>::openSolids(const fs::path& dir) {
  if (c_.solidCount() > 0) fs::create_directories(dir / "solids");
  for (std::size_t k = 0; k < c_.solidCount(); ++k) {
    const ElasticStructure& s = c_.solid(k);
    std::vector<std::string> cols{"kinetic_energy", "strain_energy"};
    for (const SolidProbe& p : s.spec().probes)
      for (const char* q : {"ux", "uy", "uz", "vx", "vy", "vz"}) cols.push_back(p.name + "_" + q);
    solidSeries_.push_back(files_.csv(dir / "solids" / (s.name() + ".csv"), cols));
  }
}

template <int D>
void RunOutputs<D>::accumulate(double dt) {
  for (std::size_t k = 0; k < average_.size(); ++k) average_[k].add(loadsOf(k), dt);
  nodal_.accumulate(dt);
  for (std::size_t k = 0; k < sensor_.size(); ++k)
    sensor_[k].add(sph::evaluateSensor(c_.fluid(), fluid_.probes[sensorProbe_[k]]), dt);
}

// sensors.csv: per sensor its interval's mean and maximum (SensorSeries),
// stamped at the middle of the interval; the first row (t = 0) the initial
// reading, which also starts the filters.
template <int D>
void RunOutputs<D>::sampleSensors() {
  if (!sensors_) return;
  const double span = sensor_.front().span();
  const double t = span > 0.0 ? c_.time() - 0.5 * span : c_.time();
  std::vector<double> row;
  for (std::size_t k = 0; k < sensor_.size(); ++k) {
    sph::SensorSeries& s = sensor_[k];
    if (span > 0.0) {
      row.push_back(s.mean());
      row.push_back(s.max());
    } else {
      const double y = s.seed(sph::evaluateSensor(c_.fluid(), fluid_.probes[sensorProbe_[k]]));
      row.push_back(y);
      row.push_back(y);
    }
    s.reset();
  }
  sensors_->row(t, row);
}

template <int D>
void RunOutputs<D>::sampleBodies() {
  for (std::size_t k = 0; k < loads_.size(); ++k) {
    LoadsAverage& avg = average_[k];
    const bool mean = avg.span() > 0.0;
    const BodyLoads L = mean ? avg.mean() : loadsOf(k);
    const double t = mean ? c_.time() - 0.5 * avg.span() : c_.time();
    avg.reset();
    std::vector<double> row;
    for (const auto* v : {&L.force, &L.moment, &L.force_pressure, &L.moment_pressure,
                          &L.force_viscous, &L.moment_viscous})
      row.insert(row.end(), v->begin(), v->end());
    loads_[k]->row(t, row);
    h5_[k]->append(t, row);
    if (k >= c_.bodyCount()) continue;
    const RigidBody& b = c_.body(k);
    std::vector<double> m;
    for (double x : b.position()) m.push_back(x);
    for (double x : b.orientation()) m.push_back(x);
    for (double x : b.velocity()) m.push_back(x);
    for (double x : b.angularVelocity()) m.push_back(x);
    motion_[k]->row(c_.time(), m);
  }
}

template <int D>
void RunOutputs<D>::sampleSolids() {
  for (std::size_t k = 0; k < solidSeries_.size(); ++k) {
    const ElasticStructure& s = c_.solid(k);
    std::vector<double> row{s.solid().kineticEnergy(), s.solid().strainEnergy()};
    for (std::size_t j = 0; j < s.spec().probes.size(); ++j) {
      Vec3 u, v;
      s.probe(j, u, v);
      row.insert(row.end(), u.begin(), u.end());
      row.insert(row.end(), v.begin(), v.end());
    }
    solidSeries_[k]->row(c_.time(), row);
  }
}

template <int D>
void RunOutputs<D>::sample() {
  sampleBodies();
  sampleSolids();
  nodal_.sample();
  const sph::Simulation<D>& sim = c_.fluid();
  if (probes_) probes_->row(sim.time(), sph::evaluateProbes(sim));
  sampleSensors();
  const auto dg = sim.diagnostics();
  // The outflow column only where the case names outflow faces. (Built from
  // an array, not by push_back: GCC 12 at -O3 without -march=native reports a
  // false -Warray-bounds in the vector's reallocation path.)
  const double cols[] = {sim.nextDt(),
                         dg.kinetic_energy,
                         dg.fluid_mass,
                         dg.max_speed,
                         static_cast<double>(sim.lostFluid()),
                         static_cast<double>(dg.lost_boundary),
                         dg.boundary_gap,
                         static_cast<double>(dg.penetrations),
                         static_cast<double>(dg.outflow_fluid)};
  const std::size_t n = std::size(cols) - (fluid_.outflow.empty() ? 1 : 0);
  diagnostics_->row(sim.time(), std::vector<double>(cols, cols + n));
}

// The solids' frames beside the particles', listed in the .pvd as part 1 + k.
template <int D>
void RunOutputs<D>::frame() {
  frames_->write(c_.fluid());
  for (std::size_t k = 0; k < c_.solidCount(); ++k) {
    const ElasticStructure& s = c_.solid(k);
    const std::string rel =
        fmt::format("frames/{}_{}_{:06d}.vtu", frames_->base(), s.name(), frames_->frames() - 1);
    writeSolidFrame(s.solid(), frames_->dir() / rel);
    frames_->addDataset(c_.time(), static_cast<int>(k + 1), rel);
  }
}

template <int D>
void RunOutputs<D>::save(StateBag& bag) const {
  files_.save(bag);
  for (std::size_t k = 0; k < average_.size(); ++k)
    bag.put("run/loads_average/" + std::to_string(k), average_[k].sums());
  for (std::size_t k = 0; k < sensor_.size(); ++k)
    bag.put("run/sensor/" + std::to_string(k), sensor_[k].state());
  nodal_.save(bag);
  std::vector<double> ft;
  std::vector<std::int64_t> fp;
  std::string fn;
  for (const auto& e : frames_->entries()) {
    ft.push_back(e.t);
    fp.push_back(e.part);
    fn += e.file + "\n";
  }
  bag.put("run/pvd/t", std::move(ft));
  bag.putInts("run/pvd/part", std::move(fp));
  bag.putText("run/pvd/files", std::move(fn));
  bag.putInt("run/frames", static_cast<std::int64_t>(frames_->frames()));
}

template <int D>
void RunOutputs<D>::restore(const StateBag& b) {
  std::vector<sph::io::FrameWriter::Entry> entries;
  const auto& ft = b.real("run/pvd/t");
  const auto& fp = b.integers("run/pvd/part", ft.size());
  const std::string& fn = b.text("run/pvd/files");
  std::size_t at = 0;
  for (std::size_t k = 0; k < ft.size(); ++k) {
    const std::size_t nl = fn.find('\n', at);
    if (nl == std::string::npos)
      throw Error(b.source + ": its frame list is damaged", Error::Kind::Input);
    entries.push_back({ft[k], static_cast<int>(fp[k]), fn.substr(at, nl - at)});
    at = nl + 1;
  }
  frames_->resume(std::move(entries), static_cast<std::size_t>(b.int1("run/frames")));
  for (std::size_t k = 0; k < average_.size(); ++k)
    average_[k].setSums(b.real("run/loads_average/" + std::to_string(k), 19));
  for (std::size_t k = 0; k < sensor_.size(); ++k)
    sensor_[k].setState(b.real("run/sensor/" + std::to_string(k), 7));
  nodal_.restore(b);
}

template <int D>
void RunOutputs<D>::truncate(const StateBag& bag) {
  files_.truncate(bag);
  restore(bag);
}

template class NodalOutput<2>;
template class NodalOutput<3>;
template class RunOutputs<2>;
template class RunOutputs<3>;

}  // namespace fsi::run
