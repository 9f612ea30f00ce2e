#include "Petsc.hpp"

#include <cstdlib>

namespace fsi::petsc {

void check(PetscErrorCode ierr, const char* what) {
  if (ierr == 0) return;
  const char* text = nullptr;
  PetscErrorMessage(ierr, &text, nullptr);
  throw Error(std::string(what) + ": PETSc error " + std::to_string(static_cast<int>(ierr)) +
              (text ? std::string(": ") + text : std::string()));
}

namespace {
void finalizeAtExit() {
  PetscBool finalized = PETSC_FALSE;
  PetscFinalized(&finalized);
  if (!finalized) PetscFinalize();
}

void startPetsc(int* argc, char*** argv) {
  PetscBool initialized = PETSC_FALSE;
  check(PetscInitialized(&initialized), "PetscInitialized");
  if (initialized) return;
  check(PetscInitialize(argc, argv, nullptr, nullptr), "PetscInitialize");
  // Errors come back to the caller as fsi::Error, not as printed tracebacks.
  check(PetscPushErrorHandler(PetscReturnErrorHandler, nullptr), "PetscPushErrorHandler");
  std::atexit(finalizeAtExit);
}
}  // namespace

void ensureInitialized() { startPetsc(nullptr, nullptr); }

}  // namespace fsi::petsc

namespace fsi {

void initialize(int* argc, char*** argv) { petsc::startPetsc(argc, argv); }

void insertOptions(const std::string& options) {
  petsc::ensureInitialized();
  petsc::check(PetscOptionsInsertString(nullptr, options.c_str()), "PetscOptionsInsertString");
}

}  // namespace fsi
