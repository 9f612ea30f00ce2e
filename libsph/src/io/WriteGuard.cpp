#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sph/io/WriteGuard.hpp>
#include <sph/io/detail/FaultHooks.hpp>

namespace sph::io {

namespace {
long envCount(const char* name) {
  const char* s = std::getenv(name);
  if (!s || !*s) return -1;
  char* end = nullptr;
  const long n = std::strtol(s, &end, 10);
  return end && *end == '\0' && n >= 0 ? n : -1;
}
}  // namespace

void beforeWrite(const std::filesystem::path& path) {
  static const char* const matching = [] {
    const char* m = std::getenv("SPHFSI_FAULT_WRITE_MATCHING");
    return m != nullptr && *m != '\0' ? m : nullptr;
  }();
  if (matching != nullptr && path.string().find(matching) != std::string::npos) {
    errno = ENOSPC;
    throwWriteError(path, "injected by SPHFSI_FAULT_WRITE_MATCHING");
  }
  static const long allowed = envCount("SPHFSI_FAULT_WRITES_AFTER");
  static long done = 0;
  if (allowed < 0) return;
  if (done >= allowed) {
    errno = ENOSPC;
    throwWriteError(path, "injected by SPHFSI_FAULT_WRITES_AFTER");
  }
  ++done;
}

long faultNanStep() {
  static const long step = envCount("SPHFSI_FAULT_NAN_AT_STEP");
  return step;
}

void throwWriteError(const std::filesystem::path& path, const std::string& what) {
  const int e = errno;
  std::string reason = e != 0 ? std::strerror(e) : what;
  if (e != 0 && !what.empty()) reason += " (" + what + ")";
  throw WriteError("cannot write " + path.string() + ": " + reason);
}

}  // namespace sph::io
