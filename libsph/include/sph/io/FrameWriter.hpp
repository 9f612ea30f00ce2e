#pragma once
/// \file FrameWriter.hpp
/// Particle frames as VTK XML PolyData (.vtp, written with the VTK library)
/// and a ParaView time collection (.pvd) whose timestep is the simulated time.
#include <filesystem>
#include <sph/Simulation.hpp>
#include <string>
#include <utility>
#include <vector>

namespace sph::io {

class FrameWriter {
 public:
  /// Frames go to `dir`/frames/<base>_NNNNNN.vtp, the collection to
  /// `dir`/<base>.pvd. Frames of that name already there (an earlier run
  /// into the same folder) are removed; removedFrames() says how many.
  FrameWriter(std::filesystem::path dir, std::string base);

  /// One dataset of the collection: its time, part and file (relative to
  /// the run's folder).
  struct Entry {
    double t;
    int part;
    std::string file;
  };
  /// For a restart: a writer that removes nothing, then resume() with the
  /// entries() and frames() of the writer being continued.
  struct Continue {};
  FrameWriter(std::filesystem::path dir, std::string base, Continue);
  /// Takes the collection of the run being continued: the frame files of
  /// this base that it does not list (written after its checkpoint) are
  /// removed, and the .pvd is rewritten.
  void resume(std::vector<Entry> entries, std::size_t frames);
  const std::vector<Entry>& entries() const { return entries_; }

  /// Writes one frame: points with velocity, pressure, density, kind
  /// (fluid = 0, wall = 1, structure = 2), id and body (the structure
  /// particles' [[body]] index, else -1), and the simulated time as field
  /// data TimeValue; through a temporary file, renamed when complete. Then
  /// rewrites the .pvd (likewise, so it always lists complete frames only).
  template <int D>
  void write(const Simulation<D>& sim);

  /// Lists another dataset of the time t in the collection, as part
  /// `part` (> 0; part 0 is the particles), file `rel` relative to the
  /// run's folder (written by the caller, complete), and rewrites the .pvd.
  /// ParaView then shows every part of a time together.
  void addDataset(double t, int part, const std::string& rel);
  /// Frame files of this run go to frames/; a part's own file should be
  /// named frames/<base>_<part name>_NNNNNN.<ext> (removed, like the
  /// particle frames, when a new run starts in the folder).
  const std::string& base() const { return base_; }
  const std::filesystem::path& dir() const { return dir_; }

  /// Particle frames written.
  std::size_t frames() const { return particleFrames_; }
  std::size_t removedFrames() const { return removed_; }
  std::filesystem::path collectionPath() const { return dir_ / (base_ + ".pvd"); }

 private:
  void writeCollection() const;
  std::filesystem::path dir_;
  std::string base_;
  std::vector<Entry> entries_;
  std::size_t particleFrames_ = 0;
  std::size_t removed_ = 0;
};

}  // namespace sph::io
