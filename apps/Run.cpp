/// \file Run.cpp
/// `sphfsi run` and `restart`: fsi::Driver with its lines printed and
/// SIGINT/SIGTERM turned into a checkpoint and a stop.
#include "Run.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <atomic>
#include <csignal>
#include <cstdio>

namespace sphfsi::app {
namespace {

/// SIGINT and SIGTERM: the signal, taken by the run after the step under
/// way (a checkpoint, then a clean stop).
std::atomic<int> gSignal{0};
extern "C" void onSignal(int s) { gSignal.store(s); }

/// Installs onSignal for SIGINT and SIGTERM while it lives.
class SignalGuard {
 public:
  SignalGuard() {
    gSignal.store(0);
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &oldInt_);
    sigaction(SIGTERM, &sa, &oldTerm_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &oldInt_, nullptr);
    sigaction(SIGTERM, &oldTerm_, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  struct sigaction oldInt_ {
  }, oldTerm_{};
};

/// Prints the run's lines to stdout as they come.
class Printer final : public fsi::RunObserver {
 public:
  void line(const std::string& text) override {
    fmt::print("{}\n", text);
    std::fflush(stdout);
  }
  int stopSignal() override { return gSignal.load(); }
};

}  // namespace

void runCase(const Case& c, const RunOptions& opt) {
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  Printer printer;
  fsi::Driver run(c, opt.run, &printer);
  if (opt.resume) run.resume(*opt.resume);
  const SignalGuard signals;
  run.run();
}

}  // namespace sphfsi::app
