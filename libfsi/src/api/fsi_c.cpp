// The C interface (fsi/fsi.h) over fsi::Participant: every call catches
// what the C++ API throws and turns it into a status code and a message.
#include <fsi/fsi.h>

#include <fsi/Participant.hpp>
#include <new>
#include <string>

struct fsi_participant {
  fsi::Participant p;
};

namespace {

thread_local std::string lastError;

int code(fsi::Error::Kind k) {
  switch (k) {
    case fsi::Error::Kind::Input:
      return FSI_ERROR_INPUT;
    case fsi::Error::Kind::Order:
      return FSI_ERROR_ORDER;
    case fsi::Error::Kind::Size:
      return FSI_ERROR_SIZE;
    case fsi::Error::Kind::Value:
      return FSI_ERROR_VALUE;
    default:
      return FSI_ERROR_RUN;
  }
}

/// Runs f on the participant; the status.
template <class P, class F>
int call(P* p, const char* name, F&& f) {
  lastError.clear();
  if (!p) {
    lastError = std::string(name) + ": the participant handle is NULL";
    return FSI_ERROR_ARGUMENT;
  }
  try {
    f(p->p);
    return FSI_OK;
  } catch (const fsi::Error& e) {
    lastError = e.what();
    return code(e.kind());
  } catch (const std::bad_alloc&) {
    lastError = std::string(name) + ": out of memory";
  } catch (const std::exception& e) {
    lastError = std::string(name) + ": " + e.what();
  }
  return FSI_ERROR_RUN;
}

int nullArgument(const char* name, const char* what) {
  lastError = std::string(name) + ": " + what + " is NULL";
  return FSI_ERROR_ARGUMENT;
}

}  // namespace

extern "C" {

const char* fsi_last_error(void) { return lastError.c_str(); }

int fsi_create_with_options(const char* case_file, const char* name, int layers, int coupling,
                            double tolerance, int max_iterations, const char* output,
                            fsi_participant** out) {
  lastError.clear();
  if (!out) return nullArgument("fsi_create", "the output handle pointer");
  *out = nullptr;
  if (!case_file) return nullArgument("fsi_create", "the case file name");
  if (coupling < FSI_EXPLICIT || coupling > FSI_IQN_ILS) {
    lastError = "fsi_create: coupling " + std::to_string(coupling) +
                " is none of FSI_EXPLICIT (0), FSI_AITKEN (1), FSI_IQN_ILS (2)";
    return FSI_ERROR_INPUT;
  }
  fsi::InterfaceOptions o;
  if (name) o.name = name;
  o.layers = layers;
  o.coupling = static_cast<fsi::Coupling>(coupling);
  o.tolerance = tolerance;
  o.max_iterations = max_iterations;
  if (output) o.output = output;
  try {
    *out = new fsi_participant{fsi::Participant(case_file, o)};
    return FSI_OK;
  } catch (const fsi::Error& e) {
    lastError = e.what();
    return code(e.kind());
  } catch (const std::exception& e) {
    lastError = std::string("fsi_create: ") + e.what();
    return FSI_ERROR_RUN;
  }
}

int fsi_create(const char* case_file, fsi_participant** out) {
  const fsi::InterfaceOptions o;
  return fsi_create_with_options(case_file, o.name.c_str(), o.layers, FSI_EXPLICIT, o.tolerance,
                                 o.max_iterations, nullptr, out);
}

void fsi_destroy(fsi_participant* p) { delete p; }

int fsi_dimension(const fsi_participant* p, int* dim) {
  if (!dim) return nullArgument("fsi_dimension", "dim");
  return call(p, "fsi_dimension", [&](const fsi::Participant& q) { *dim = q.dimension(); });
}

int fsi_set_interface_mesh(fsi_participant* p, const double* coordinates, size_t n_nodes,
                           const int64_t* facets, size_t n_facets, const int64_t* ids) {
  if (!coordinates || !facets)
    return nullArgument("fsi_set_interface_mesh", !coordinates ? "coordinates" : "facets");
  return call(p, "fsi_set_interface_mesh", [&](fsi::Participant& q) {
    const std::size_t D = static_cast<std::size_t>(q.dimension());
    q.setInterfaceMesh(
        {coordinates, n_nodes * D}, {facets, n_facets * D},
        ids ? std::span<const std::int64_t>(ids, n_nodes) : std::span<const std::int64_t>());
  });
}

int fsi_initialize(fsi_participant* p) {
  return call(p, "fsi_initialize", [](fsi::Participant& q) { q.initialize(); });
}

int fsi_interface_particles(const fsi_participant* p, size_t* count) {
  if (!count) return nullArgument("fsi_interface_particles", "count");
  return call(p, "fsi_interface_particles",
              [&](const fsi::Participant& q) { *count = q.interfaceParticles(); });
}

int fsi_write_displacements(fsi_participant* p, const double* u, size_t n) {
  if (!u) return nullArgument("fsi_write_displacements", "the buffer");
  return call(p, "fsi_write_displacements", [&](fsi::Participant& q) {
    q.writeDisplacements({u, n});
  });
}

int fsi_write_velocities(fsi_participant* p, const double* v, size_t n) {
  if (!v) return nullArgument("fsi_write_velocities", "the buffer");
  return call(p, "fsi_write_velocities", [&](fsi::Participant& q) { q.writeVelocities({v, n}); });
}

int fsi_advance(fsi_participant* p, double dt) {
  return call(p, "fsi_advance", [&](fsi::Participant& q) { q.advance(dt); });
}

int fsi_read_forces(const fsi_participant* p, double* f, size_t n) {
  if (!f) return nullArgument("fsi_read_forces", "the buffer");
  return call(p, "fsi_read_forces", [&](const fsi::Participant& q) { q.readForces({f, n}); });
}

int fsi_max_time_step_size(const fsi_participant* p, double* dt) {
  if (!dt) return nullArgument("fsi_max_time_step_size", "dt");
  return call(p, "fsi_max_time_step_size",
              [&](const fsi::Participant& q) { *dt = q.maxTimeStepSize(); });
}

int fsi_fluid_time_step_size(const fsi_participant* p, double* dt) {
  if (!dt) return nullArgument("fsi_fluid_time_step_size", "dt");
  return call(p, "fsi_fluid_time_step_size",
              [&](const fsi::Participant& q) { *dt = q.fluidTimeStepSize(); });
}

int fsi_is_coupling_ongoing(const fsi_participant* p) {
  bool on = false;
  call(p, "fsi_is_coupling_ongoing",
       [&](const fsi::Participant& q) { on = q.isCouplingOngoing(); });
  return on ? 1 : 0;
}

int fsi_time(const fsi_participant* p, double* t) {
  if (!t) return nullArgument("fsi_time", "t");
  return call(p, "fsi_time", [&](const fsi::Participant& q) { *t = q.time(); });
}

int fsi_requires_writing_checkpoint(fsi_participant* p) {
  bool r = false;
  call(p, "fsi_requires_writing_checkpoint",
       [&](fsi::Participant& q) { r = q.requiresWritingCheckpoint(); });
  return r ? 1 : 0;
}

int fsi_requires_reading_checkpoint(fsi_participant* p) {
  bool r = false;
  call(p, "fsi_requires_reading_checkpoint",
       [&](fsi::Participant& q) { r = q.requiresReadingCheckpoint(); });
  return r ? 1 : 0;
}

int fsi_iterations(const fsi_participant* p, int* iterations) {
  if (!iterations) return nullArgument("fsi_iterations", "iterations");
  return call(p, "fsi_iterations",
              [&](const fsi::Participant& q) { *iterations = q.iterations(); });
}

int fsi_write_checkpoint(const fsi_participant* p, const char* path) {
  return call(p, "fsi_write_checkpoint", [&](const fsi::Participant& q) {
    if (!path) throw fsi::Error("fsi_write_checkpoint: path is NULL", fsi::Error::Kind::Value);
    q.writeCheckpoint(path);
  });
}

int fsi_read_checkpoint(fsi_participant* p, const char* path) {
  return call(p, "fsi_read_checkpoint", [&](fsi::Participant& q) {
    if (!path) throw fsi::Error("fsi_read_checkpoint: path is NULL", fsi::Error::Kind::Value);
    q.readCheckpoint(path);
  });
}

int fsi_finalize(fsi_participant* p) {
  return call(p, "fsi_finalize", [](fsi::Participant& q) { q.finalize(); });
}

}  // extern "C"
