#include "ExportLoads.hpp"

#include <fmt/format.h>

#include <fsi/Case.hpp>
#include <fsi/Error.hpp>
#include <fsi/LoadsH5.hpp>
#include <fsi/NodalLoads.hpp>
#include <fsi/StructuralMesh.hpp>
#include <fstream>
#include <set>

namespace sphfsi::app {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const std::string& msg) {
  throw fsi::CaseError("export-loads: error: " + msg);
}

/// The [[load_mesh]] whose history is on `mesh`: by name, or by the mesh
/// file the run recorded (loads/<name>_nodal.mesh).
std::string findName(const ExportOptions& opt, const fs::path& loads) {
  if (!opt.name.empty()) {
    if (!fs::exists(loads / (opt.name + "_nodal.h5")))
      fail(fmt::format("{} has no load history '{}' (loads/{}_nodal.h5)", opt.run.string(),
                       opt.name, opt.name));
    return opt.name;
  }
  std::vector<std::string> all, match;
  const fs::path want = fs::absolute(opt.mesh).lexically_normal();
  for (const auto& e : fs::directory_iterator(loads)) {
    const std::string f = e.path().filename().string();
    if (f.size() < 9 || f.substr(f.size() - 9) != "_nodal.h5") continue;
    const std::string name = f.substr(0, f.size() - 9);
    all.push_back(name);
    std::ifstream in(loads / (name + "_nodal.mesh"));
    std::string recorded;
    std::getline(in, recorded);
    if (recorded == want.string() || fs::path(recorded).filename() == opt.mesh.filename())
      match.push_back(name);
  }
  if (all.empty())
    fail(fmt::format("{} holds no nodal load history: the case needs a [[load_mesh]]",
                     loads.string()));
  if (match.size() == 1) return match.front();
  if (match.empty() && all.size() == 1) return all.front();
  std::string list;
  for (const auto& n : all) list += (list.empty() ? "" : ", ") + n;
  fail(fmt::format("{} of the run's load meshes ({}) {} {}: give --name", match.size(), list,
                   match.empty() ? "was recorded on" : "match", opt.mesh.string()));
}

}  // namespace

void exportLoads(const ExportOptions& opt) {
  if (opt.format != "calculix") fail("--format: only \"calculix\" is written");
  const fs::path loads = opt.run / "loads";
  if (!fs::is_directory(loads))
    fail(fmt::format("{}: no loads/ folder: not the output folder of a run", opt.run.string()));
  const std::string name = findName(opt, loads);
  const fs::path h5 = loads / (name + "_nodal.h5");
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  try {
    fsi::readLoadsH5(h5.string(), columns, rows);
  } catch (const fsi::Error& e) {
    fail(e.what());
  }
  // Columns: t, Fx..Mz, then n<id>_x, n<id>_y[, n<id>_z].
  const int dim = columns.size() > 7 && columns.back().back() == 'z' ? 3 : 2;
  std::vector<std::int64_t> ids;
  for (std::size_t c = 7; c < columns.size(); c += static_cast<std::size_t>(dim)) {
    const std::string& col = columns[c];
    ids.push_back(std::stoll(col.substr(1, col.find('_') - 1)));
  }
  fsi::StructuralMesh mesh;
  try {
    mesh = fsi::readStructuralMesh(opt.mesh.string(), dim);
  } catch (const fsi::Error& e) {
    fail(e.what());
  }
  const std::set<std::int64_t> known(mesh.ids.begin(), mesh.ids.end());
  for (std::int64_t id : ids)
    if (!known.count(id))
      fail(fmt::format("node {} of the history {} is not in {}: the run used another mesh", id,
                       h5.string(), opt.mesh.string()));
  std::vector<double> times;
  std::vector<std::vector<double>> nodal;
  for (const auto& r : rows) {
    times.push_back(r[0]);
    nodal.emplace_back(r.begin() + 7, r.end());
  }
  const fs::path out = opt.output.empty() ? loads / (name + "_calculix.inp") : opt.output;
  const fs::path tmp = fs::path(out.string() + ".tmp");
  {
    std::ofstream f(tmp);
    if (!f) fail(fmt::format("cannot write {}", tmp.string()));
    try {
      fsi::writeCalculixLoads(f, dim, ids, times, nodal, opt.time,
                              fmt::format("sphfsi export-loads: the fluid's loads on {} from run "
                                          "{} ([[load_mesh]] '{}')",
                                          opt.mesh.string(), opt.run.string(), name));
    } catch (const fsi::Error& e) {
      fail(e.what());
    }
    f.close();
    if (!f) fail(fmt::format("writing {} failed", tmp.string()));
  }
  fs::rename(tmp, out);
  fmt::print("export-loads: {} nodes, {} output times{} -> {}\n", ids.size(), times.size(),
             opt.time >= 0.0 ? fmt::format(" (the one nearest t = {:g} s)", opt.time) : "",
             out.string());
}

}  // namespace sphfsi::app
