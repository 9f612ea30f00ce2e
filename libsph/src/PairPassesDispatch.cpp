// Picks the pair passes' variant for this CPU (PairPasses.hpp). Compiled
// with the build's own flags; SPH_PASSES_MULTI is set when the variants
// avx512, avx2 and sse2 are compiled (a portable x86-64 build), otherwise
// the one variant is namespace `build`, named SPH_PASSES_ONE_NAME ("native"
// in a -march=native build, "generic" on another architecture).
#include <cstdlib>
#include <sph/Error.hpp>
#include <string>
#include <vector>

#include "PairPasses.hpp"

namespace sph::detail {

#define SPH_DECLARE_PASSES(ns)                              \
  namespace ns {                                            \
  template <int D>                                          \
  std::unique_ptr<PairPasses<D>> make();                    \
  extern template std::unique_ptr<PairPasses<2>> make<2>(); \
  extern template std::unique_ptr<PairPasses<3>> make<3>(); \
  }
#if SPH_PASSES_MULTI
SPH_DECLARE_PASSES(avx512)
SPH_DECLARE_PASSES(avx2)
SPH_DECLARE_PASSES(sse2)
#else
SPH_DECLARE_PASSES(build)
#endif
#undef SPH_DECLARE_PASSES

namespace {

#if SPH_PASSES_MULTI
// The x86-64 micro-architecture levels the variants are compiled for
// (-march=x86-64-v4 and -v3). g++ 12 names the levels; clang 14 (the fuzz
// build) only their features.
bool cpuRuns(const std::string& isa) {
  __builtin_cpu_init();
#if defined(__clang__)
  const bool v3 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                  __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2");
  const bool v4 = v3 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                  __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
                  __builtin_cpu_supports("avx512vl");
#else
  const bool v3 = __builtin_cpu_supports("x86-64-v3");
  const bool v4 = __builtin_cpu_supports("x86-64-v4");
#endif
  if (isa == "avx512") return v4;
  if (isa == "avx2") return v3;
  return isa == "sse2";
}
constexpr const char* kVariants[] = {"avx512", "avx2", "sse2"};
#else
constexpr const char* kVariants[] = {SPH_PASSES_ONE_NAME};
bool cpuRuns(const std::string& isa) { return isa == kVariants[0]; }
#endif

/// Why `isa` cannot serve here, or "" when it can: not a variant of this
/// build, or one this CPU does not run.
std::string refusal(const std::string& isa) {
  std::string names;
  bool known = false;
  for (const char* v : kVariants) {
    known = known || isa == v;
    names += std::string(names.empty() ? "" : ", ") + v;
  }
  if (!known) return "this build has the pair loops for " + names + " only";
  if (!cpuRuns(isa)) return "this CPU does not run " + isa + " instructions";
  return "";
}

std::string pick() {
  const char* env = std::getenv("SPHFSI_ISA");
  if (env && *env) {
    const std::string want = env;
    if (const std::string why = refusal(want); !why.empty())
      throw Error("SPHFSI_ISA=" + want + ": " + why +
                  "; leave SPHFSI_ISA unset to take the widest the CPU runs");
    return want;
  }
  for (const char* v : kVariants)
    if (cpuRuns(v)) return v;
  return kVariants[std::size(kVariants) - 1];
}

const std::string& chosen() {
  static const std::string isa = pick();
  return isa;
}

}  // namespace

PassParams passParams(const CaseParams& prm, const Murnaghan& eos, double h) {
  const double c0 = eos.c0();
  PassParams pp;
  pp.kernel = prm.numerics.kernel;
  pp.eos = eos;
  pp.h = h;
  pp.eta2 = 0.01 * h * h;
  pp.supp2 = 4.0 * h * h;
  pp.q1 = prm.fluid.q1;
  pp.q2 = prm.fluid.q2;
  pp.visc2 = 2.0 * prm.fluid.viscosity;
  pp.bvisc = prm.fluid.boundary_viscosity;
  pp.diff = 2.0 * prm.numerics.density_diffusion * h * c0;
  pp.kH = prm.fluid.rho0 / (c0 * c0);
  pp.g = prm.gravityVector();
  pp.diffuse = prm.numerics.density_diffusion > 0.0;
  return pp;
}

const char* pairPassesIsa() { return chosen().c_str(); }

std::vector<std::string> pairPassesIsas() {
  std::vector<std::string> all;
  for (const char* v : kVariants)
    if (cpuRuns(v)) all.emplace_back(v);
  return all;
}

template <int D>
std::unique_ptr<PairPasses<D>> makePairPasses(const std::string& isa) {
  if (const std::string why = refusal(isa); !why.empty())
    throw Error("pair passes: " + isa + ": " + why);
#if SPH_PASSES_MULTI
  if (isa == "avx512") return avx512::make<D>();
  if (isa == "avx2") return avx2::make<D>();
  return sse2::make<D>();
#else
  return build::make<D>();
#endif
}

template <int D>
std::unique_ptr<PairPasses<D>> makePairPasses() {
  return makePairPasses<D>(chosen());
}
template std::unique_ptr<PairPasses<2>> makePairPasses<2>();
template std::unique_ptr<PairPasses<3>> makePairPasses<3>();
template std::unique_ptr<PairPasses<2>> makePairPasses<2>(const std::string&);
template std::unique_ptr<PairPasses<3>> makePairPasses<3>(const std::string&);

}  // namespace sph::detail
