#pragma once
/// \file PairPasses.hpp
/// Internal to libsph: the passes over particle pairs (the full rate
/// evaluation, the continuity pass, the Shepard filter) and the packing of
/// the fields they read. They hold nearly all of a step's arithmetic, so
/// PairPasses.cpp is compiled once per instruction set (AVX-512, AVX2,
/// SSE2 on x86-64; the host's alone in a -march=native build) and
/// makePairPasses() picks, at run time, the widest one the CPU runs
/// (docs/performance.md). Each compiled variant lives in its own namespace
/// (SPH_PASSES_ISA) and hides its buffers behind this interface.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <sph/Eos.hpp>
#include <sph/NeighborGrid.hpp>
#include <sph/Params.hpp>
#include <sph/Particles.hpp>
#include <string>
#include <vector>

namespace sph::detail {

/// Cells per kernel support 2h: cells of size 2h / kReach, stencils of
/// (2 kReach + 1)^D cells. Measured on the bench cases (2 threads): in 3D
/// cells of size h (5x5x5) beat 2h by 7 %; in 2D cells of size 2h (3x3)
/// beat h by 1.6x, since a cell of size h holds only ~2 particles there and
/// the buffer fill is then paid for too few targets.
template <int D>
inline constexpr int kReach = D == 2 ? 1 : 2;

/// Target cells per buffer: up to kGroup consecutive cells of a row along x
/// share one buffer, the union of their stencils, so that a buffer fill
/// serves more targets for a few more candidates. Measured on the bench
/// cases (2 threads, ns per particle-step): in 3D 2 cells 373, 1 cell 398,
/// 3 cells 388, 4 cells 414; in 2D (cells of 2h, 8 particles each) 2 cells
/// 90 against 86 for 1.
template <int D>
inline constexpr int kGroup = D == 2 ? 1 : 2;

/// The constants of the pair loops, in double; each variant rounds them to
/// its loops' precision. eta2 = 0.01 h^2, supp2 = (2h)^2, visc2 = 2 x the
/// dynamic viscosity, diff = 2 delta h c0, kH = rho0 / c0^2.
struct PassParams {
  KernelType kernel = KernelType::WendlandC2;
  Murnaghan eos;
  double h = 0, eta2 = 0, supp2 = 0, q1 = 0, q2 = 0, visc2 = 0, bvisc = 0, diff = 0, kH = 0;
  std::array<double, 3> g{};
  bool diffuse = false;  ///< density diffusion on (numerics.density_diffusion > 0)
};

/// The case's constants for smoothing length h.
PassParams passParams(const CaseParams& prm, const Murnaghan& eos, double h);

/// What the full evaluation returns for the time-step limits and the
/// penetration check.
struct RateMaxima {
  double cmax = 0, mumax = 0, amax2 = 0;
  double gap = 0;  ///< nearest fluid-boundary pair [m]; infinite if none
};

template <int D>
class PairPasses {
 public:
  virtual ~PairPasses() = default;
  /// Copies the fields the passes read from the particles (sorted by
  /// cell): with `eos` also p / rho^2 and the sound speed, which only the
  /// full evaluation reads. `layout` numbers the particles' order: the
  /// fields that change only with it (mass, kind) are copied again when it
  /// differs from the last pack's.
  virtual void pack(const Particles<D>& P, const Murnaghan* eos, std::uint64_t layout) = 0;
  /// The full evaluation over the packed fields: accelerations (gravity
  /// included; zero for boundary particles) and density rates into P, the
  /// fluid's forces on the structure particles into fpress and fvisc (zero
  /// on entry).
  virtual RateMaxima rates(Particles<D>& P, const CellGrid<D>& grid, const PassParams& prm,
                           std::array<std::vector<double>, D>& fpress,
                           std::array<std::vector<double>, D>& fvisc) = 0;
  /// Continuity only: P.drho.
  virtual void density(Particles<D>& P, const CellGrid<D>& grid, const PassParams& prm) = 0;
  /// The Shepard density of each fluid particle into out (the others are
  /// left as they are).
  virtual void shepard(const Particles<D>& P, const CellGrid<D>& grid, const PassParams& prm,
                       std::vector<double>& out) = 0;
  virtual std::size_t bytes() const = 0;
};

/// The passes compiled for the widest instruction set this CPU runs, or
/// the one the environment variable SPHFSI_ISA names (avx512, avx2, sse2;
/// sph::Error if this build lacks it or the CPU cannot run it).
template <int D>
std::unique_ptr<PairPasses<D>> makePairPasses();

/// The instruction set makePairPasses() picks ("avx512", "avx2", "sse2";
/// "native" in a -march=native build).
const char* pairPassesIsa();

/// The variants this build has and this CPU runs, widest first, and one
/// of them by name (the tests compare them).
std::vector<std::string> pairPassesIsas();
template <int D>
std::unique_ptr<PairPasses<D>> makePairPasses(const std::string& isa);

}  // namespace sph::detail
