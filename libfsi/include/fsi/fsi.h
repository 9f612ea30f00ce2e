/* fsi.h: the C interface of the sphfsi coupler (fsi::Participant,
 * Participant.hpp), for structural codes in C or, through the module
 * sphfsi (sphfsi.f90), Fortran.
 *
 *   fsi_participant* p;
 *   if (fsi_create("fluid.toml", &p) != FSI_OK) { puts(fsi_last_error()); ... }
 *   fsi_set_interface_mesh(p, coords, n_nodes, facets, n_facets, NULL);
 *   fsi_initialize(p);
 *   while (fsi_is_coupling_ongoing(p)) { ... fsi_advance(p, dt); ... }
 *   fsi_finalize(p);
 *   fsi_destroy(p);
 *
 * Every function returns FSI_OK (0) or an error code; fsi_last_error()
 * then gives the message (the C++ API's exception text, naming the call
 * to make first, the expected buffer size, the entry that is not finite...),
 * valid until the next call on this thread. Buffers are interleaved by
 * node: entry k * dim + d is component d of node k. Sizes are counts of
 * nodes or facets (the library multiplies by the dimension).
 */
#ifndef SPHFSI_FSI_H
#define SPHFSI_FSI_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct fsi_participant fsi_participant;

enum fsi_status {
  FSI_OK = 0,
  FSI_ERROR_INPUT = 1,   /* a bad case file, mesh or parameter */
  FSI_ERROR_ORDER = 2,   /* a call out of order (see the message for the call to make first) */
  FSI_ERROR_SIZE = 3,    /* a buffer of the wrong size */
  FSI_ERROR_VALUE = 4,   /* a NaN or infinite input value */
  FSI_ERROR_RUN = 5,     /* the simulation failed (unstable, PETSc, I/O) */
  FSI_ERROR_ARGUMENT = 6 /* a null handle or pointer */
};

enum fsi_coupling { FSI_EXPLICIT = 0, FSI_AITKEN = 1, FSI_IQN_ILS = 2 };

/* The message of the last error on this thread ("" if none). */
const char* fsi_last_error(void);

/* Creates a participant for the fluid of a case file. */
int fsi_create(const char* case_file, fsi_participant** out);
/* Same, with the interface options (InterfaceOptions); output may be NULL. */
int fsi_create_with_options(const char* case_file, const char* name, int layers, int coupling,
                            double tolerance, int max_iterations, const char* output,
                            fsi_participant** out);
/* Frees the participant (NULL is allowed). */
void fsi_destroy(fsi_participant* p);

int fsi_dimension(const fsi_participant* p, int* dim);
/* coordinates: n_nodes * dim; facets: n_facets * dim node references, ids[k]
 * of node k when ids is not NULL, else 0-based indices. */
int fsi_set_interface_mesh(fsi_participant* p, const double* coordinates, size_t n_nodes,
                           const int64_t* facets, size_t n_facets, const int64_t* ids);
int fsi_initialize(fsi_participant* p);
int fsi_interface_particles(const fsi_participant* p, size_t* count);

/* n: the buffer's length in numbers (must be n_nodes * dim). */
int fsi_write_displacements(fsi_participant* p, const double* u, size_t n);
int fsi_write_velocities(fsi_participant* p, const double* v, size_t n);
int fsi_advance(fsi_participant* p, double dt);
int fsi_read_forces(const fsi_participant* p, double* f, size_t n);

int fsi_max_time_step_size(const fsi_participant* p, double* dt);
int fsi_fluid_time_step_size(const fsi_participant* p, double* dt);
/* Returns 1 while the coupling goes on, 0 when it has ended or on error. */
int fsi_is_coupling_ongoing(const fsi_participant* p);
int fsi_time(const fsi_participant* p, double* t);
/* Return 1 or 0 (0 on error too). */
int fsi_requires_writing_checkpoint(fsi_participant* p);
int fsi_requires_reading_checkpoint(fsi_participant* p);
int fsi_iterations(const fsi_participant* p, int* iterations);
/* Restart (fsi::Participant::writeCheckpoint, readCheckpoint): between
   time windows, the fluid's whole state to an HDF5 file; read into a new
   participant of the same case and mesh after fsi_initialize. */
int fsi_write_checkpoint(const fsi_participant* p, const char* path);
int fsi_read_checkpoint(fsi_participant* p, const char* path);
int fsi_finalize(fsi_participant* p);

#ifdef __cplusplus
}
#endif

#endif /* SPHFSI_FSI_H */
