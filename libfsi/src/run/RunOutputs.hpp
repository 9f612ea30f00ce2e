#pragma once
/// \file RunOutputs.hpp
/// Everything a run writes between its checkpoints (internal to libfsi,
/// fsi::Driver's): the particle frames and the solids' beside them, the
/// probe and diagnostics rows, each structure's loads (CSV and HDF5) and
/// motion, each solid's series, each load mesh's nodal loads. The appended
/// files are created afresh or, on a restart, resumed at the lengths a
/// checkpoint recorded; the same lengths let a rollback cut them back.
#include <filesystem>
#include <fsi/Case.hpp>
#include <fsi/Coupler.hpp>
#include <fsi/LoadsH5.hpp>
#include <fsi/NodalLoads.hpp>
#include <fsi/StateBag.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <sph/Probes.hpp>
#include <sph/io/CsvWriter.hpp>
#include <sph/io/FrameWriter.hpp>
#include <string>
#include <vector>

namespace fsi::run {

/// The appended files of a run (CSV and HDF5 series): each opened new or
/// resumed at the length a checkpoint recorded; save() records every
/// file's length by its path relative to the run's folder, truncate()
/// cuts every file back to the lengths a bag recorded.
class OutputFiles {
 public:
  OutputFiles(std::filesystem::path dir, const StateBag* resume)
      : dir_(std::move(dir)), resume_(resume) {}
  std::unique_ptr<sph::io::CsvWriter> csv(const std::filesystem::path& path,
                                          const std::vector<std::string>& columns);
  std::unique_ptr<LoadsH5> h5(const std::filesystem::path& path,
                              const std::vector<std::string>& columns);
  void save(StateBag& bag) const;
  void truncate(const StateBag& bag);

 private:
  std::string key(const char* kind, const std::filesystem::path& path) const;
  std::filesystem::path dir_;
  const StateBag* resume_;
  std::vector<sph::io::CsvWriter*> csv_;
  std::vector<LoadsH5*> h5_;
};

/// Per [[load_mesh]]: its body's loads as nodal forces on the mesh.
template <int D>
class NodalOutput {
 public:
  /// Ties the bodies' particles to the meshes: throws (before anything is
  /// written) when a mesh is not its body's.
  NodalOutput(const Coupler<D>& c, const std::vector<LoadMeshSpec>& specs, double dp);
  /// loads/<name>_nodal.csv and .h5, and loads/<name>_nodal.mesh (the
  /// mesh file's path, which export-loads looks the history up by).
  void open(const std::filesystem::path& dir, OutputFiles& files);
  const std::vector<NodalLoads>& loads() const { return loads_; }
  void accumulate(double dt);
  void sample();
  void save(StateBag& bag) const;
  void restore(const StateBag& bag);

 private:
  void add(std::size_t k, double dt);
  const Coupler<D>& c_;
  const std::vector<LoadMeshSpec>& specs_;
  std::vector<NodalLoads> loads_;
  std::vector<std::unique_ptr<sph::io::CsvWriter>> csv_;
  std::vector<std::unique_ptr<LoadsH5>> h5_;
};

/// The run's outputs in the run's folder. sample() writes one row of every
/// series, frame() one frame of the particles and the solids.
template <int D>
class RunOutputs {
 public:
  /// Opens the files in `dir`: new ones (an earlier run's frames removed:
  /// removedFrames()), or with `resume` those of the checkpointed run, cut
  /// back to its lengths and continued. `nodal`: the load meshes' ties.
  RunOutputs(const Coupler<D>& c, const sph::CaseParams& fluid, NodalOutput<D>& nodal,
             const std::filesystem::path& dir, const StateBag* resume);
  /// After each coupled step of length dt: the loads' averages.
  void accumulate(double dt);
  /// One row of each series at the coupler's time (the loads' rows the
  /// means since the last).
  void sample();
  /// The particles' frame and the solids' beside it.
  void frame();
  /// The files' lengths, the averages under way and the frames listed.
  void save(StateBag& bag) const;
  /// The averages and the frames of a bag (after a resume or a truncate).
  void restore(const StateBag& bag);
  /// Cuts the files back to the lengths of a bag save() filled, and takes
  /// its averages and frames (a rollback).
  void truncate(const StateBag& bag);

  std::size_t frames() const { return frames_->frames(); }
  std::size_t removedFrames() const { return frames_->removedFrames(); }
  std::filesystem::path collectionPath() const { return frames_->collectionPath(); }
  bool hasProbes() const { return probes_ != nullptr; }
  bool hasSensors() const { return sensors_ != nullptr; }

 private:
  void openBodies(const std::filesystem::path& dir);
  void openSolids(const std::filesystem::path& dir);
  void sampleBodies();
  void sampleSolids();
  void sampleSensors();
  /// Series k's loads now: structure k's, or past them the named walls'.
  BodyLoads loadsOf(std::size_t k) const;
  const Coupler<D>& c_;
  const sph::CaseParams& fluid_;
  NodalOutput<D>& nodal_;
  OutputFiles files_;
  std::optional<sph::io::FrameWriter> frames_;
  std::unique_ptr<sph::io::CsvWriter> probes_, diagnostics_, sensors_;
  // The probes that are sensors (their indices in the case's list) and
  // their series since the last row.
  std::vector<std::size_t> sensorProbe_;
  std::vector<sph::SensorSeries> sensor_;
  // Per structure: its loads (CSV, HDF5) and, for a rigid body, its motion.
  // The named walls (their indices in the fluid's list) follow the
  // structures in loads_, h5_ and average_.
  std::vector<std::unique_ptr<sph::io::CsvWriter>> loads_, motion_;
  std::vector<std::size_t> namedWall_;
  std::vector<std::unique_ptr<LoadsH5>> h5_;
  std::vector<LoadsAverage> average_;
  // Per solid: its energies and probes.
  std::vector<std::unique_ptr<sph::io::CsvWriter>> solidSeries_;
};

}  // namespace fsi::run
