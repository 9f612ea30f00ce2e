#pragma once
/// \file Participant.hpp
/// The coupler as a library for an external structural code: the code owns
/// its structure and its time loop, and this object owns the fluid (the
/// case's fluid, walls, gates and any bodies or solids of its own) and the
/// exchange. Modelled on preCICE's `Participant`.
///
///     fsi::Participant p("fluid.toml");           // or Participant(params)
///     p.setInterfaceMesh(coordinates, facets);     // the wetted surface
///     p.initialize();
///     std::vector<double> f(p.nodeCount() * p.dimension());
///     while (p.isCouplingOngoing()) {
///       const double dt = p.fluidTimeStepSize();  // or any dt <= maxTimeStepSize()
///       p.readForces(f);                           // the fluid's loads now
///       ... advance the structure by dt under f ...
///       p.writeDisplacements(u);                   // the nodes at t + dt
///       p.writeVelocities(v);
///       p.advance(dt);                             // the fluid: t -> t + dt
///     }
///     p.finalize();
///
/// Buffers are flat and interleaved by node: entry k * dimension() + d is
/// component d (x, y[, z]) of node k, nodes in the order of the
/// coordinates given to setInterfaceMesh(). The caller sizes them; a wrong
/// size is an fsi::Error. Units are SI: m, m/s, N (N per metre of depth in
/// 2D).
///
/// Calls follow a state machine (construct -> setInterfaceMesh ->
/// initialize -> {write*, advance, read*}... -> finalize); a call out of
/// order throws fsi::Error naming the call to make first. Every failure,
/// the fluid's included, arrives as fsi::Error.
///
/// No PETSc, Eigen, VTK or toml++ type appears here; the dimension is the
/// case's (2 or 3), chosen at run time.
#include <cstdint>
#include <fsi/Coupling.hpp>
#include <fsi/Error.hpp>
#include <memory>
#include <span>
#include <sph/Params.hpp>
#include <string>

namespace fsi {

/// How the external structure meets the fluid.
struct InterfaceOptions {
  std::string name = "external";  ///< in messages and output file names
  /// Boundary particle layers under the interface mesh, inside the
  /// structure (the fluid's kernel support needs 2h / dp of them: 3 for
  /// h = 1.3 dp).
  int layers = 3;
  /// Explicit: one pass per time window (staggered: the structure advances
  /// under the loads at the window's start). Aitken / IQN-ILS: the external
  /// code repeats each window (requiresReadingCheckpoint()) until the
  /// displacements it writes agree with those the fluid saw, within
  /// `tolerance` relative to the displacement; at most `max_iterations`.
  Coupling coupling = Coupling::Explicit;
  double tolerance = 1e-4;
  int max_iterations = 20;
  /// The run's folder: every file `sphfsi run` of the case writes there
  /// (frames with the solids' beside them, probes.csv, diagnostics.csv,
  /// loads/ of the case's bodies and solids, their [[load_mesh]] nodal
  /// loads, solids/), and loads/<name>.csv and .h5 of this interface, and
  /// log.txt, the run's log (its set-up, progress and warnings). A failure
  /// (NaN, fluid lost, dt collapse) writes the last good state into
  /// checkpoints/ there. Empty: nothing is written.
  std::string output;
  /// OpenMP threads of the fluid (omp_set_num_threads at initialize());
  /// 0: OpenMP's default (OMP_NUM_THREADS, else every core).
  int threads = 0;
  /// The run's log lines also to standard output.
  bool echo = false;
};

class Participant {
 public:
  /// The fluid of a case file (its [[body]] and [[solid]] sections, if
  /// any, are simulated too, by this library). Throws fsi::Error with the
  /// case reader's message (file, line, key) on a bad file.
  explicit Participant(const std::string& caseFile, const InterfaceOptions& options = {});
  /// The fluid given as parameters (validated here).
  explicit Participant(const sph::CaseParams& fluid, const InterfaceOptions& options = {});
  ~Participant();
  Participant(Participant&&) noexcept;
  Participant& operator=(Participant&&) noexcept;
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// 2 or 3, the case's.
  int dimension() const;

  /// The wetted surface of the structure in its reference configuration,
  /// closed around the structure's volume: `coordinates` holds
  /// dimension() numbers per node; `facets` holds dimension() node
  /// references per facet (segments in 2D, triangles in 3D), either
  /// orientation. The references are `ids[k]` of node k when ids are given
  /// (the caller's numbering: 1-based, or a mesh's tags), else 0-based
  /// indices into the coordinates. A reference to no node, a repeated id,
  /// a non-finite coordinate or a surface that is not closed throws.
  void setInterfaceMesh(std::span<const double> coordinates, std::span<const std::int64_t> facets,
                        std::span<const std::int64_t> ids = {});
  /// Builds the fluid and the interface particles (fluid inside the
  /// structure is not created) and evaluates the initial loads.
  void initialize();

  std::size_t nodeCount() const;
  /// The interface particles the fluid holds for the structure.
  std::size_t interfaceParticles() const;

  /// The nodes' displacements from the reference configuration [m] and
  /// velocities [m/s] at the end of the next advance(): the state of the
  /// structure after its own step. Not written: unchanged since the last.
  void writeDisplacements(std::span<const double> displacements);
  void writeVelocities(std::span<const double> velocities);
  /// The fluid steps from time() to time() + dt (several steps, the nodes
  /// moving linearly in time between the states, when dt exceeds its
  /// stable step). 0 < dt <= maxTimeStepSize().
  void advance(double dt);
  /// The fluid's forces on the nodes: the mean over the last advance's
  /// fluid steps (the initial loads before the first), mapped
  /// conservatively (their sum and their moment about any point are those
  /// of the fluid's forces on the interface particles, to round-off).
  void readForces(std::span<double> forces) const;

  /// Time left to the case's end time: the longest advance() allowed [s].
  double maxTimeStepSize() const;
  /// The fluid's stable dt for its next step: advance() by this much takes
  /// one fluid step [s].
  double fluidTimeStepSize() const;
  /// Whether the case's end time is still ahead.
  bool isCouplingOngoing() const;
  /// The coupled time [s] (the start of the current window while iterating).
  double time() const;

  /// Implicit coupling: true at the start of a time window (save your
  /// structure's state), and false otherwise or when explicit.
  bool requiresWritingCheckpoint();
  /// Implicit coupling: true after an advance() that did not converge (put
  /// your structure back to the saved state, read the new forces and step
  /// again); the window's time has not moved.
  bool requiresReadingCheckpoint();
  /// Sub-iterations of the last completed window (1 when explicit).
  int iterations() const;

  /// Restart. Between time windows (not while iterating one): writes the
  /// fluid's whole state, this participant's (the interface nodes' states
  /// and loads, the relaxation's history) and the case's bodies' and
  /// solids' to an HDF5 file, through a temporary file renamed when
  /// complete. Save your structure's state at the same time.
  void writeCheckpoint(const std::string& path) const;
  /// A new participant of the same case, interface mesh and options, after
  /// initialize(): takes the state of a checkpoint; with your structure
  /// put back to its state of then, the windows that follow repeat the
  /// saved run's bit for bit. Throws fsi::Error (kind Input) when the file
  /// is not a checkpoint of this case and mesh.
  void readCheckpoint(const std::string& path);

  /// Ends the coupling: the run's last frame and rows are written (its
  /// end state, as `sphfsi run` ends), and every later call throws.
  void finalize();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fsi
