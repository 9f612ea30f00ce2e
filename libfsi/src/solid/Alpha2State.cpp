// The checkpoint's access to TSALPHA2's private state, kept out of
// ElasticSolid.cpp (a change of that file changes how the compiler
// inlines and contracts its element kernels, and their last bits).
#include "Alpha2State.hpp"

#include <petsc/private/tsimpl.h>  // ts->steprestart, ts->steprollback, ts->data

#include <algorithm>

namespace fsi {

namespace {

/// The leading members of TSALPHA2's private data in PETSc 3.18
/// (src/ts/impls/implicit/alpha/alpha2.c, TS_Alpha) up to its parameters.
/// TSALPHA2 keeps the acceleration of the last step (A1) there and starts
/// the next step from it; PETSc has no call to read or set it, and a
/// checkpoint must hold it for a restart to repeat the steps bit for bit
/// (TSRestartStep would estimate it afresh, a different number).
struct Alpha2Members {
  PetscReal stage_time, shift_V, shift_A, scale_F;
  Vec X0, Xa, X1, V0, Va, V1, A0, Aa, A1;
  Vec vec_dot;
  PetscReal Alpha_m, Alpha_f, Gamma, Beta;
};

// The data must look like the layout above: its parameters those
// TSAlpha2GetParams returns, and A1 a vector of n entries.

Vec alpha2Acceleration(TS ts, std::size_t n) {
  PetscBool isAlpha2 = PETSC_FALSE;
  if (PetscObjectTypeCompare(reinterpret_cast<PetscObject>(ts), TSALPHA2, &isAlpha2) != 0 ||
      !isAlpha2 || !ts->data)
    return nullptr;
  const auto* m = static_cast<const Alpha2Members*>(ts->data);
  PetscReal am = 0, af = 0, g = 0, b = 0;
  if (TSAlpha2GetParams(ts, &am, &af, &g, &b) != 0) return nullptr;
  if (m->Alpha_m != am || m->Alpha_f != af || m->Gamma != g || m->Beta != b || !m->A1)
    return nullptr;
  PetscClassId id = 0;
  PetscInt size = 0;
  if (PetscObjectGetClassId(reinterpret_cast<PetscObject>(m->A1), &id) != 0 || id != VEC_CLASSID ||
      VecGetSize(m->A1, &size) != 0 || static_cast<std::size_t>(size) != n)
    return nullptr;
  return m->A1;
}

}  // namespace

bool saveAlpha2Acceleration(TS ts, std::size_t n, double* a) {
  const Vec A = alpha2Acceleration(ts, n);
  if (!A || ts->steprestart) return false;
  const PetscScalar* x = nullptr;
  if (VecGetArrayRead(A, &x) != 0) return false;
  std::copy(x, x + n, a);
  VecRestoreArrayRead(A, &x);
  return true;
}

bool loadAlpha2Acceleration(TS ts, std::size_t n, const double* a) {
  const Vec A = alpha2Acceleration(ts, n);
  PetscScalar* x = nullptr;
  if (!A || VecGetArray(A, &x) != 0) return false;
  std::copy(a, a + n, x);
  VecRestoreArray(A, &x);
  ts->steprestart = PETSC_FALSE;
  ts->steprollback = PETSC_FALSE;
  return true;
}

}  // namespace fsi
