#include "ExportLoads.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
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

/// A complete deck around the loads file `loads` (ccx runs it as it is):
/// the mesh included, its material, the fixed node sets, one step.
void writeDeck(const ExportOptions& opt, int dim, const fs::path& loads,
               const std::vector<double>& times, const fs::path& out) {
  double E = 0, nu = 0, rho = 0;
  char tail = 0;
  if (std::sscanf(opt.material.c_str(), "%lf,%lf,%lf%c", &E, &nu, &rho, &tail) != 3 || !(E > 0.0) ||
      !(nu >= 0.0 && nu < 0.5) || !(rho > 0.0))
    fail(
        fmt::format("--material \"{}\": give E,nu,rho (E > 0 Pa, 0 <= nu < 0.5, rho > 0 "
                    "kg/m^3), e.g. --material 67.5e9,0.3,2700",
                    opt.material));
  if (opt.fix.empty())
    fail("--fix: name the mesh's node sets held fixed (a deck without them has a free body)");
  const bool dynamic = opt.deck == "dynamic";
  // The loads' own time resolution: the history's smallest output interval.
  double dt = 0.0;
  for (std::size_t k = 1; k < times.size(); ++k)
    if (times[k] > times[k - 1] && (dt == 0.0 || times[k] - times[k - 1] < dt))
      dt = times[k] - times[k - 1];
  if (dynamic && !(dt > 0.0)) fail("--deck dynamic needs a load history of two rows or more");
  std::ofstream d(out);
  if (!d) fail(fmt::format("cannot write {}", out.string()));
  d << fmt::format(
      "** sphfsi export-loads: a complete {} deck for ccx, the fluid's loads of run {} on {}\n"
      "** The loads act at the nodes the mesh's boundary puts them on (the wetted facets'),\n"
      "** clamped nodes included: a fixed node's load goes to its reaction.\n"
      "*INCLUDE, INPUT={}\n"
      "*MATERIAL, NAME=SPHFSI_MATERIAL\n*ELASTIC\n{:.12g}, {:.12g}\n*DENSITY\n{:.12g}\n"
      "*SOLID SECTION, ELSET=EALL, MATERIAL=SPHFSI_MATERIAL\n{}",
      opt.deck, opt.run.string(), opt.mesh.string(), fs::absolute(opt.mesh).string(), E, nu, rho,
      dim == 2 ? "1.\n" : "");
  d << "*BOUNDARY\n";
  for (const std::string& set : opt.fix) d << set << ", 1, " << dim << "\n";
  if (dynamic) {
    // DIRECT: every increment dt, the history's own (ccx's automatic
    // stepping would step over an impact without a word).
    d << fmt::format("*STEP, INC={}\n*DYNAMIC, DIRECT\n{:.12g}, {:.12g}\n",
                     static_cast<long>(std::ceil(times.back() / dt)) + 10, dt, times.back());
  } else {
    d << "*STEP\n*STATIC\n";
  }
  d << "*INCLUDE, INPUT=" << fs::absolute(loads).string() << "\n";
  d << "*NODE FILE\nU\n*EL FILE\nS\n*NODE PRINT, NSET=" << opt.print << "\nU\n*END STEP\n";
  d.close();
  if (!d) fail(fmt::format("writing {} failed", out.string()));
}

void exportLoads(const ExportOptions& opt) {
  if (opt.format != "calculix") fail("--format: only \"calculix\" is written");
  if (!opt.deck.empty() && opt.deck != "static" && opt.deck != "dynamic")
    fail(fmt::format("--deck \"{}\": \"static\" or \"dynamic\"", opt.deck));
  if (opt.deck == "dynamic" && opt.time >= 0.0)
    fail("--deck dynamic takes the whole history: leave out --time");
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
  const bool deck = !opt.deck.empty();
  const fs::path target =
      opt.output.empty()
          ? loads / (name + (deck ? "_" + opt.deck + ".inp" : std::string("_calculix.inp")))
          : opt.output;
  // A deck's loads go beside it, the deck itself to the target.
  const fs::path out =
      deck ? fs::path(target.parent_path() / (target.stem().string() + "_loads.inp")) : target;
  // A static deck without --time: the history's last instant.
  ExportOptions use = opt;
  if (opt.deck == "static" && use.time < 0.0) use.time = times.back();
  const fs::path tmp = fs::path(out.string() + ".tmp");
  {
    std::ofstream f(tmp);
    if (!f) fail(fmt::format("cannot write {}", tmp.string()));
    try {
      fsi::writeCalculixLoads(f, dim, ids, times, nodal, use.time,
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
  if (deck) {
    const fs::path tmpDeck = fs::path(target.string() + ".tmp");
    writeDeck(opt, dim, out, times, tmpDeck);
    fs::rename(tmpDeck, target);
  }
  fmt::print("export-loads: {} nodes, {} output times{} -> {}{}\n", ids.size(), times.size(),
             use.time >= 0.0 ? fmt::format(" (the one nearest t = {:g} s)", use.time) : "",
             out.string(), deck ? fmt::format(", deck {}", target.string()) : std::string());
}

}  // namespace sphfsi::app
