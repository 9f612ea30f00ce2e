#pragma once
// Validation through the product: a shipped case run by fsi::Driver, as
// `sphfsi run` runs it, with only the overrides a test names, the files it
// writes read back, and each figure checked against its published bound.
//
//  - runShipped() runs data/cases/<name>.toml into
//    <build>/validation-runs/<name>[_dp<spacing>][_t<end>][_paper]/ and
//    reuses a complete run there of the same case, overrides and test
//    binary (the validation test of a case and its regression guards read
//    one run). A run that stops early fails the test.
//  - check() holds a figure to its published bound. A figure listed in
//    tests/validation/known_misses.txt (case, figure, why) is a known miss:
//    reported, not failed, unless SPHFSI_VALIDATION_STRICT=1 (as
//    scripts/validate.py runs them); a known miss that passes is reported
//    so that the list can be corrected.
//  - With SPHFSI_VALIDATION_REPORT=FILE every check appends a line to FILE
//    (tab-separated: case, figure, value, bound, pass/miss), which
//    scripts/validate.py turns into docs/validation/README.md's table.
//  - With SPHFSI_VALIDATION_FULL=1 the spacing override is dropped: the
//    case runs at its shipped (full) resolution.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fsi/Case.hpp>
#include <fsi/Driver.hpp>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include "support/CaseRun.hpp"

namespace sphtest {

/// The overrides a validation test may name: a spacing (its CI
/// resolution) and an end time; 0: the case's own.
struct Overrides {
  double spacing = 0.0;
  double end_time = 0.0;
};

/// A finished run of a shipped case: its folder, the case as run (after
/// the overrides) and its label in reports ("yeh_petroff3d, dp = 0.02 m").
struct ShippedRun {
  std::filesystem::path dir;
  fsi::Case c;
  std::string label;
  bool complete = false;
};

inline bool envFlag(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && std::string(v) == "1";
}

inline std::string fileText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A figure of a validation case against its published bound [lo, hi].
struct Figure {
  std::string name;  ///< "impact peak", as the table shows it
  double value = 0;  ///< the run's
  double lo = -INFINITY, hi = INFINITY;
  std::string bound;  ///< the bound as the table shows it ("within 20 % of 115 N")
  std::string shown;  ///< the value as the table shows it ("+37 %"); default: value
};

/// `value` within `rel` of `ref`, shown as its relative error.
inline Figure relative(const std::string& name, double value, double ref, double rel,
                       const std::string& refText) {
  char v[64], b[128];
  std::snprintf(v, sizeof v, "%+.1f %%", 100.0 * (value / ref - 1.0));
  std::snprintf(b, sizeof b, "within %g %% of %s", 100.0 * rel, refText.c_str());
  const double lo = ref * (1.0 - rel), hi = ref * (1.0 + rel);
  return {name, value, std::min(lo, hi), std::max(lo, hi), b, v};
}

/// `value` within `tol` of `ref` (absolute), shown with its unit.
inline Figure absolute(const std::string& name, double value, double ref, double tol,
                       const std::string& unit) {
  char v[64], b[128];
  const std::string u = unit.empty() ? "" : " " + unit;
  std::snprintf(v, sizeof v, "%.4g%s", value, u.c_str());
  std::snprintf(b, sizeof b, "%.4g ± %.4g%s", ref, tol, u.c_str());
  return {name, value, ref - tol, ref + tol, b, v};
}

/// `value` at most `max` (a relative error, an RMS as a fraction), shown in per cent.
inline Figure atMost(const std::string& name, double value, double max) {
  char v[64], b[64];
  std::snprintf(v, sizeof v, "%.1f %%", 100.0 * value);
  std::snprintf(b, sizeof b, "at most %g %%", 100.0 * max);
  return {name, value, -INFINITY, max, b, v};
}

/// The run reached the case's end time.
inline Figure runsToTheEnd(const ShippedRun& r) {
  char b[64];
  std::snprintf(b, sizeof b, "to its end time, %g s", r.c.fluid.numerics.end_time);
  return {"runs through sphfsi's driver",
          r.complete ? 1.0 : 0.0,
          1.0,
          1.0,
          b,
          r.complete ? "to the end" : "stopped early"};
}

/// The known misses: "case<TAB>figure<TAB>why" lines of
/// tests/validation/known_misses.txt (case without its resolution).
inline const std::map<std::string, std::string>& knownMisses() {
  static const std::map<std::string, std::string> misses = [] {
    std::map<std::string, std::string> m;
    std::ifstream in(sourcePath("tests/validation/known_misses.txt"));
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      const auto a = line.find('\t'), b = line.find('\t', a + 1);
      if (a == std::string::npos || b == std::string::npos) continue;
      m[line.substr(0, a) + "\t" + line.substr(a + 1, b - a - 1)] = line.substr(b + 1);
    }
    return m;
  }();
  return misses;
}

/// Holds figure f of run r to its bound (see the file's comment).
inline void check(const ShippedRun& r, const Figure& f) {
  const std::string caseName = r.label.substr(0, r.label.find(','));
  const bool pass = f.value >= f.lo && f.value <= f.hi;  // NaN fails
  const auto known = knownMisses().find(caseName + "\t" + f.name);
  const bool isKnown = known != knownMisses().end();
  const std::string shown = f.shown.empty() ? std::to_string(f.value) : f.shown;
  std::printf("validation | %s | %s | %s | bound %s | %s\n", r.label.c_str(), f.name.c_str(),
              shown.c_str(), f.bound.c_str(),
              pass ? (isKnown ? "passes (listed as a known miss: correct the list)" : "pass")
                   : (isKnown ? "MISS (known)" : "MISS"));
  if (const char* report = std::getenv("SPHFSI_VALIDATION_REPORT")) {
    std::ofstream out(report, std::ios::app);
    out << r.label << '\t' << f.name << '\t' << shown << '\t' << f.bound << '\t'
        << (pass ? "pass" : "miss") << '\t' << (isKnown ? known->second : "") << '\n';
  }
  if (pass) return;
  if (isKnown && !envFlag("SPHFSI_VALIDATION_STRICT")) return;
  ADD_FAILURE() << r.label << ": " << f.name << " = " << shown << " misses its bound " << f.bound
                << (isKnown ? " (a known miss: " + known->second + ")" : "");
}

inline ShippedRun runShipped(const std::string& name, Overrides o = {}) {
  namespace fs = std::filesystem;
  const fs::path file = sourcePath("data/cases/" + name + ".toml");
  ShippedRun r;
  r.c = fsi::loadFullCase(file.string());
  if (envFlag("SPHFSI_VALIDATION_FULL")) o.spacing = 0.0;
  std::string tag = name;
  char buf[64];
  if (o.spacing > 0.0) {
    r.c.fluid.numerics.spacing = o.spacing;
    std::snprintf(buf, sizeof buf, "_dp%g", o.spacing);
    tag += buf;
  }
  if (o.end_time > 0.0) {
    r.c.fluid.numerics.end_time = o.end_time;
    std::snprintf(buf, sizeof buf, "_t%g", o.end_time);
    tag += buf;
  }
  const char* setup = std::getenv("SPHFSI_SETUP");
  if (setup != nullptr && std::string(setup) == "paper") tag += "_paper";
  if (const char* b = std::getenv("SPHFSI_BOUNDARY")) tag += std::string("_") + b;
  applySetup(r.c.fluid);
  sph::validate(r.c.fluid);
  std::snprintf(buf, sizeof buf, ", dp = %g m", r.c.fluid.numerics.spacing);
  r.label = name + buf;
  r.dir = fs::path(SPHFSI_BINARY_DIR) / "validation-runs" / tag;
  // What makes a run the same: the case, the overrides, the setup and this
  // build of the code (the test binary, which links the libraries).
  std::error_code ec;
  const auto built = fs::last_write_time("/proc/self/exe", ec).time_since_epoch().count();
  const std::string stamp = fileText(file) + "\n" + tag + "\n" + std::to_string(built) + "\n";
  fs::create_directories(r.dir.parent_path());
  // One process runs it; another test of the same case waits, then reuses.
  const int lock = ::open((r.dir.string() + ".lock").c_str(), O_CREAT | O_RDWR, 0644);
  if (lock >= 0) ::flock(lock, LOCK_EX);
  if (fileText(r.dir / "validation-run.stamp") == stamp) {
    r.complete = true;
  } else {
    fs::remove_all(r.dir);
    fsi::RunOptions opt;
    opt.output = r.dir;
    opt.case_path = file.string();
    opt.case_text = fileText(file);
    opt.progress_seconds = 60.0;
    // The run's log into its folder (log.txt); its warnings and its end
    // also to the test's output.
    struct Quiet : fsi::RunObserver {
      std::ofstream log;
      void line(const std::string& text) override {
        log << text << '\n' << std::flush;
        if (text.find("warning") != std::string::npos || text.rfind("done", 0) == 0)
          std::printf("%s\n", text.c_str());
      }
    } quiet;
    fs::create_directories(r.dir);
    quiet.log.open(r.dir / "log.txt");
    try {
      fsi::Driver run(r.c, opt, &quiet);
      run.run();
      std::ofstream(r.dir / "validation-run.stamp", std::ios::binary) << stamp;
      r.complete = true;
    } catch (const fsi::RunFailure& e) {
      ADD_FAILURE() << "the shipped case " << r.label << " did not run to its end (exit code "
                    << e.code() << "): " << e.what();
    }
  }
  if (lock >= 0) ::close(lock);
  check(r, runsToTheEnd(r));  // a row of the table: a case that cannot run to its end misses
  return r;
}

/// A column of a CSV file the run wrote, by name (ADD_FAILURE if missing).
inline std::vector<double> column(const Table& t, const std::string& name) {
  for (std::size_t k = 0; k < t.names.size(); ++k)
    if (t.names[k] == name) return t.cols[k];
  ADD_FAILURE() << "no column " << name;
  return {};
}

}  // namespace sphtest
