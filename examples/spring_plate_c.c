/* spring_plate_c: an external structural code in C coupled to the sphfsi
 * fluid through the C API (fsi/fsi.h).
 *
 * The same plate on a spring as spring_plate_cpp.cpp (read that one for
 * the model): a rigid plate, 0.1 m x 0.06 m, 3 kg per metre of depth, on a
 * vertical spring of 2000 N/m, stepped exactly for a load held constant
 * over each step; the tank of water around it is sphfsi's.
 *
 *   spring_plate_c CASE.toml OUT.csv [FRAMES_DIR]
 *
 * OUT.csv: t, y, v, Fy every 5 ms, byte for byte what the C++ and Fortran
 * examples write for the same run.
 */
#include <fsi/fsi.h>
#include <math.h>
#include <stdio.h>

static const double kMass = 500.0 * 0.1 * 0.06; /* [kg/m] */
static const double kStiffness = 2000.0;        /* [N/m per m] */
static const double kGravity = 9.81;            /* [m/s^2] */
static const double kSampleEvery = 0.005;       /* [s] */

/* One step of m y'' = F - k y - m g with F constant (exact). */
static void step_spring(double* y, double* v, double force, double dt) {
  const double w = sqrt(kStiffness / kMass);
  const double yeq = (force - kMass * kGravity) / kStiffness;
  const double c = cos(w * dt);
  const double s = sin(w * dt);
  const double d = *y - yeq;
  *y = yeq + d * c + (*v / w) * s;
  *v = *v * c - d * w * s;
}

/* Prints the last error and gives its code: every call is checked. */
static int check(int status, const char* what) {
  if (status != FSI_OK) fprintf(stderr, "spring_plate_c: %s: %s (code %d)\n", what, fsi_last_error(), status);
  return status;
}

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s CASE.toml OUT.csv [FRAMES_DIR]\n", argv[0]);
    return 1;
  }
  /* 1. The fluid of the case file (explicit coupling, 3 particle layers). */
  fsi_participant* fluid = NULL;
  if (check(fsi_create_with_options(argv[1], "plate", 3, FSI_EXPLICIT, 1e-4, 20,
                                    argc > 3 ? argv[3] : NULL, &fluid),
            "create"))
    return 2;

  /* 2. The interface mesh: 4 corners (x, y interleaved) and 4 segments of
   *    0-based node indices, counter-clockwise. */
  const double corners[8] = {0.15, 0.06, 0.25, 0.06, 0.25, 0.12, 0.15, 0.12};
  const int64_t segments[8] = {0, 1, 1, 2, 2, 3, 3, 0};
  if (check(fsi_set_interface_mesh(fluid, corners, 4, segments, 4, NULL), "mesh") ||
      check(fsi_initialize(fluid), "initialize"))
    return 2;
  size_t particles = 0;
  fsi_interface_particles(fluid, &particles);
  printf("plate: %zu interface particles\n", particles);

  /* 3. Buffers: 2 numbers per node, 4 nodes. */
  double forces[8], displacement[8] = {0}, velocity[8] = {0};
  double y = 0.0, v = 0.0, t = 0.0, dt = 0.0, next_sample = 0.0, fy = 0.0;
  FILE* out = fopen(argv[2], "w");
  if (!out) {
    perror(argv[2]);
    return 1;
  }

  /* 4. The time loop: forces in, structure step, state out, fluid step. */
  while (fsi_is_coupling_ongoing(fluid)) {
    if (check(fsi_fluid_time_step_size(fluid, &dt), "dt") ||
        check(fsi_read_forces(fluid, forces, 8), "read forces"))
      return 3;
    fy = 0.0;
    for (int k = 1; k < 8; k += 2) fy += forces[k];
    fsi_time(fluid, &t);
    if (t >= next_sample) {
      fprintf(out, "%23.16E,%23.16E,%23.16E,%23.16E\n", t, y, v, fy);
      while (next_sample <= t) next_sample += kSampleEvery;
    }
    step_spring(&y, &v, fy, dt);
    for (int k = 1; k < 8; k += 2) {
      displacement[k] = y;
      velocity[k] = v;
    }
    if (check(fsi_write_displacements(fluid, displacement, 8), "write displacements") ||
        check(fsi_write_velocities(fluid, velocity, 8), "write velocities") ||
        check(fsi_advance(fluid, dt), "advance"))
      return 3;
  }
  fsi_read_forces(fluid, forces, 8);
  fy = 0.0;
  for (int k = 1; k < 8; k += 2) fy += forces[k];
  fsi_time(fluid, &t);
  fprintf(out, "%23.16E,%23.16E,%23.16E,%23.16E\n", t, y, v, fy);
  fclose(out);
  printf("plate: t = %.6g s, heave %.6g m\n", t, y);
  check(fsi_finalize(fluid), "finalize");
  fsi_destroy(fluid);
  return 0;
}
