#pragma once
/// \file Probes.hpp
/// Time-series probes evaluated on a running simulation.
#include <sph/Simulation.hpp>
#include <string>
#include <vector>

namespace sph {

/// A fluid particle counts for the surface and front probes only if it is
/// connected: at least this many other fluid particles lie within 1.5 dp.
/// Isolated droplets and sprays are so ignored.
inline constexpr int kConnectedNeighbours = 2;

/// Column names of the case's probes, in the order evaluateProbes returns
/// the values: a probe's name, or for a velocity probe `<name>_vx`,
/// `<name>_vy` (and `<name>_vz` in 3D).
std::vector<std::string> probeColumns(const CaseParams& params);

/// Values of the case's probes, in their order:
/// - Pressure: Shepard-normalised SPH interpolation of the fluid pressure at
///   the point, sum_j (m_j/rho_j) p_j W / sum_j (m_j/rho_j) W [Pa]; NaN if no
///   fluid within 2h.
/// - SurfaceHeight: top of the highest connected fluid particle (centre +
///   dp/2) whose horizontal distance to the gauge is at most dp/2 in every
///   horizontal coordinate [m]; NaN if the gauge is dry.
/// - Front: largest x of a connected fluid particle centred above
///   min_height, plus dp/2 [m]; NaN if there is none.
/// - Velocity: Shepard-normalised SPH interpolation of the fluid velocity
///   at the point, D values [m/s]; NaN if no fluid within 2h.
template <int D>
std::vector<double> evaluateProbes(const Simulation<D>& sim);

/// Whether a probe is also a sensor, read every step and written per
/// output interval as the interval's mean and maximum (`sensors.csv`):
/// the pressure and wall-pressure probes.
bool isSensor(const ProbeSpec& probe);

/// A sensor's reading now: what evaluateProbes gives for it.
template <int D>
double evaluateSensor(const Simulation<D>& sim, const ProbeSpec& probe);

/// One sensor's series between two output rows. Each step's reading passes
/// a first-order low-pass filter when the probe has a cut-off f_c (a
/// sensor's bandwidth): dy/dt = (x - y) / tau, tau = 1 / (2 pi f_c), the
/// reading held over the step it ends, so that
///     y_n = y_{n-1} + (1 - exp(-dt_n / tau)) (x_n - y_{n-1}),
/// exact for a piecewise-constant input (a unit step gives 1 - exp(-t/tau)
/// at every step, whatever the steps). The filter starts at the first
/// reading (no ramp from zero); a step with no reading (NaN: a dry
/// pressure probe) restarts it at the next. The interval's mean is the
/// time average sum y_n dt_n / sum dt_n over the steps with a reading, its
/// maximum the largest y_n; both NaN when no step had one.
class SensorSeries {
 public:
  explicit SensorSeries(double cutoff_hz = 0.0) : cutoff_(cutoff_hz) {}
  /// The reading at the end of a step of length dt > 0.
  void add(double x, double dt);
  /// A reading outside any interval (the initial one): seeds the filter
  /// and returns the filtered value (x itself, or NaN).
  double seed(double x);
  /// Length of the interval so far, readings or not [s].
  double span() const { return span_; }
  double mean() const;
  double max() const;
  /// A new interval; the filter's state is kept.
  void reset();
  /// The state as numbers (a checkpoint), and back.
  std::vector<double> state() const;
  void setState(const std::vector<double>& s);

 private:
  double filter(double x, double dt);
  double cutoff_;
  double y_ = 0.0;
  bool primed_ = false;  // y_ holds a filtered reading
  double sum_ = 0.0, weight_ = 0.0, span_ = 0.0, max_ = 0.0;
  bool any_ = false;  // the interval has a reading
};

}  // namespace sph
