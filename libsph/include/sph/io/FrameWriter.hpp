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
  /// Frames go to `dir`/frames/<base>_NNNNNN.vtp, the collection to `dir`/<base>.pvd.
  FrameWriter(std::filesystem::path dir, std::string base);

  /// Writes one frame: points with velocity, pressure, density, kind
  /// (fluid = 0, wall = 1, structure = 2) and id; then rewrites the .pvd
  /// (through a temporary file, so it always lists complete frames only).
  template <int D>
  void write(const Simulation<D>& sim);

  std::size_t frames() const { return entries_.size(); }
  std::filesystem::path collectionPath() const { return dir_ / (base_ + ".pvd"); }

 private:
  void writeCollection() const;
  std::filesystem::path dir_;
  std::string base_;
  std::vector<std::pair<double, std::string>> entries_;  // time, relative file
};

}  // namespace sph::io
