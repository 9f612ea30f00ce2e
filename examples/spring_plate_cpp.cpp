// spring_plate_cpp: an external structural code coupled to the sphfsi fluid
// through the C++ API (fsi/Participant.hpp).
//
// The structure is this program's own: a rigid plate, 0.1 m x 0.06 m, of
// 3 kg per metre of depth, on a vertical spring of 2000 N/m, under gravity
// and the fluid's forces. Its model is one degree of freedom, the heave y,
// stepped exactly for a load held constant over each step. The fluid (the
// tank of water around the plate) is sphfsi's, read from a case file.
//
//   spring_plate_cpp CASE.toml OUT.csv [FRAMES_DIR]
//
// writes the heave history to OUT.csv: t, y, v, Fy every 5 ms (the first
// step past each multiple), in the format the C and Fortran examples use,
// so that the three files can be compared byte for byte.
#include <cmath>
#include <cstdio>
#include <fsi/Participant.hpp>
#include <vector>

namespace {

// The plate: its corners (the interface mesh, counter-clockwise; x, y of
// each), mass, spring and gravity.
const std::vector<double> kCorners{0.15, 0.06, 0.25, 0.06, 0.25, 0.12, 0.15, 0.12};
const double kMass = 500.0 * 0.1 * 0.06;  // [kg/m]: density x area
const double kStiffness = 2000.0;         // [N/m per m]
const double kGravity = 9.81;             // [m/s^2]
const double kSampleEvery = 0.005;        // [s] between rows of OUT.csv

// One step of m y'' = F - k y - m g with F constant: the exact solution
// about the step's equilibrium y_eq = (F - m g) / k.
void stepSpring(double& y, double& v, double force, double dt) {
  const double w = std::sqrt(kStiffness / kMass);
  const double yeq = (force - kMass * kGravity) / kStiffness;
  const double c = std::cos(w * dt);
  const double s = std::sin(w * dt);
  const double d = y - yeq;
  y = yeq + d * c + (v / w) * s;
  v = v * c - d * w * s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s CASE.toml OUT.csv [FRAMES_DIR]\n", argv[0]);
    return 1;
  }
  try {
    // 1. The fluid of the case file; frames for ParaView if a folder is given.
    fsi::InterfaceOptions options;
    options.name = "plate";
    if (argc > 3) options.output = argv[3];
    fsi::Participant fluid(argv[1], options);

    // 2. The interface mesh: the plate's outline, 4 nodes and 4 segments
    //    (node indices, 0-based; pass ids for another numbering).
    const std::vector<std::int64_t> segments{0, 1, 1, 2, 2, 3, 3, 0};
    fluid.setInterfaceMesh(kCorners, segments);
    fluid.initialize();
    std::printf("plate: %zu interface particles\n", fluid.interfaceParticles());

    // 3. Buffers: 2 numbers per node (x, y), nodes in the order given.
    const std::size_t n = fluid.nodeCount() * 2;
    std::vector<double> forces(n), displacement(n, 0.0), velocity(n, 0.0);
    double y = 0.0, v = 0.0;  // heave from the rest position [m], [m/s]

    std::FILE* out = std::fopen(argv[2], "w");
    if (!out) {
      std::perror(argv[2]);
      return 1;
    }
    double nextSample = 0.0;
    auto sample = [&](double t, double fy) {
      std::fprintf(out, "%23.16E,%23.16E,%23.16E,%23.16E\n", t, y, v, fy);
      while (nextSample <= t) nextSample += kSampleEvery;
    };

    // 4. The time loop: read the fluid's forces, step the structure under
    //    them, hand its new state to the fluid, and let the fluid step.
    while (fluid.isCouplingOngoing()) {
      const double dt = fluid.fluidTimeStepSize();  // one fluid step per window
      fluid.readForces(forces);
      double fy = 0.0;
      for (std::size_t k = 1; k < n; k += 2) fy += forces[k];  // the plate's resultant
      if (fluid.time() >= nextSample) sample(fluid.time(), fy);
      stepSpring(y, v, fy, dt);
      for (std::size_t k = 1; k < n; k += 2) {
        displacement[k] = y;  // the plate moves rigidly: every node by y
        velocity[k] = v;
      }
      fluid.writeDisplacements(displacement);
      fluid.writeVelocities(velocity);
      fluid.advance(dt);
    }
    fluid.readForces(forces);
    double fy = 0.0;
    for (std::size_t k = 1; k < n; k += 2) fy += forces[k];
    sample(fluid.time(), fy);
    std::printf("plate: t = %.6g s, heave %.6g m\n", fluid.time(), y);
    fluid.finalize();
    std::fclose(out);
    return 0;
  } catch (const fsi::Error& e) {
    // Every failure arrives as fsi::Error, with a message naming its cause.
    std::fprintf(stderr, "spring_plate_cpp: %s\n", e.what());
    return 2;
  }
}
