#pragma once
/// \file CaseReader.hpp
/// The case-file reader's class (internal to libfsi/src/case): each section
/// of the file into the parameter structs. CaseFile.cpp reads the fluid's
/// sections and runs the whole case's checks; CaseStructures.cpp the
/// bodies', load meshes', [run] and [petsc].
#include <toml++/toml.h>

#include <fsi/Case.hpp>
#include <string>
#include <string_view>

#include "TomlReader.hpp"

namespace fsi::caseread {

class Reader : TomlReader {
 public:
  explicit Reader(const std::string& file) : TomlReader(file) {}
  Case read(const toml::table& top);

 private:
  void readCase(const Table& top, sph::CaseParams& p);
  void readFluid(const Table& top, sph::FluidParams& f) const;
  void readNumerics(const Table& top, sph::NumericsParams& n) const;
  void readPhysics(const Table& top, sph::CaseParams& p) const;
  void readFluidBlocks(const Table& top, sph::CaseParams& p) const;
  void readWalls(const Table& top, sph::CaseParams& p) const;
  void readGates(const Table& top, sph::CaseParams& p) const;
  void readDomain(const Table& top, sph::CaseParams& p) const;
  void readOutput(const Table& top, sph::OutputParams& o) const;
  void readProbes(const Table& top, sph::CaseParams& p) const;
  void readBodies(const Table& top, Case& c) const;
  void readPetsc(const Table& top, Case& c) const;
  void readRun(const Table& top, Case& c) const;
  void readLoadMeshes(const Table& top, Case& c) const;
  void checkCase(const Table& top, Case& c) const;
  toml::source_position positionOf(const Table& top, const std::string& key) const;
  bool paper_ = false;  ///< [numerics] setup = "paper"
  /// The DOF named by key `key` of `t` ("x", "y", "z", "rx", "ry", "rz").
  std::size_t dofIndex(const Table& t, std::string_view key, const toml::node& n) const;
};

}  // namespace fsi::caseread
