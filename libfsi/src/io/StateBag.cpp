#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fsi/Error.hpp>
#include <fsi/StateBag.hpp>
#include <sph/io/WriteGuard.hpp>
#include <sph/io/detail/FaultHooks.hpp>

namespace fsi {

namespace {
// HDF5 1.10 keeps a file whose H5Fclose failed (a full disk) in its table
// of open objects, and crashes closing it again when the library ends
// (H5F__close_cb): at exit, or, parallel HDF5, in the callback it hangs on
// MPI_COMM_SELF when it starts after MPI (PETSc's MPI_Finalize runs it).
// So HDF5 starts here, at load time, before MPI, with its atexit handler
// off: it never ends, and a file a full disk broke is never touched
// again. Nothing needs the ending: the writers flush after every row and
// a checkpoint is whole or absent.
const bool kHdf5Started = (H5dont_atexit(), H5open(), true);
}  // namespace

namespace {

[[noreturn]] void missing(const StateBag& b, const std::string& name, const char* what) {
  throw Error(b.source + ": " + what + " '" + name + "' (not a checkpoint of this case?)",
              Error::Kind::Input);
}

/// HDF5 errors are reported by the callers, not printed.
struct QuietHdf5 {
  H5E_auto2_t handler = nullptr;
  void* data = nullptr;
  QuietHdf5() {
    H5Eget_auto2(H5E_DEFAULT, &handler, &data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, handler, data); }
};

/// One dataset: rank 1 of `n` elements of `type` (a null dataspace when n = 0).
bool writeDataset(hid_t file, hid_t lcpl, const std::string& name, hid_t type, std::size_t n,
                  const void* data) {
  const hsize_t dims[1] = {n};
  const hid_t space = n ? H5Screate_simple(1, dims, nullptr) : H5Screate(H5S_NULL);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_obj_track_times(dcpl, 0);  // no modification time: same state, same bytes
  const hid_t d = H5Dcreate2(file, name.c_str(), type, space, lcpl, dcpl, H5P_DEFAULT);
  bool ok = d >= 0;
  if (ok && n) ok = H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0;
  if (d >= 0) ok = H5Dclose(d) >= 0 && ok;
  H5Pclose(dcpl);
  H5Sclose(space);
  return ok;
}

}  // namespace

const std::vector<double>& StateBag::real(const std::string& name, std::size_t size) const {
  const auto it = reals.find(name);
  if (it == reals.end()) missing(*this, name, "no entry");
  if (size != npos && it->second.size() != size) missing(*this, name, "a wrong size of");
  return it->second;
}

const std::vector<std::int64_t>& StateBag::integers(const std::string& name,
                                                    std::size_t size) const {
  const auto it = ints.find(name);
  if (it == ints.end()) missing(*this, name, "no entry");
  if (size != npos && it->second.size() != size) missing(*this, name, "a wrong size of");
  return it->second;
}

const std::string& StateBag::text(const std::string& name) const {
  const auto it = texts.find(name);
  if (it == texts.end()) missing(*this, name, "no entry");
  return it->second;
}

std::size_t StateBag::bytes() const {
  std::size_t b = 0;
  for (const auto& [k, v] : reals) b += k.size() + 8 * v.size();
  for (const auto& [k, v] : ints) b += k.size() + 8 * v.size();
  for (const auto& [k, v] : texts) b += k.size() + v.size();
  return b;
}

void writeStateBag(const StateBag& bag, const std::string& path) {
  namespace fs = std::filesystem;
  const std::string tmp = path + ".tmp";
  sph::io::beforeWrite(path);
  QuietHdf5 quiet;
  errno = 0;
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST);
  const hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  if (file < 0) sph::io::throwWriteError(tmp, "HDF5 could not create it");
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  bool ok = true;
  for (const auto& [name, v] : bag.reals)
    ok = ok && writeDataset(file, lcpl, name, H5T_NATIVE_DOUBLE, v.size(), v.data());
  for (const auto& [name, v] : bag.ints)
    ok = ok && writeDataset(file, lcpl, name, H5T_NATIVE_INT64, v.size(), v.data());
  for (const auto& [name, s] : bag.texts)  // bytes (unsigned char), not an HDF5 string
    ok = ok && writeDataset(file, lcpl, name, H5T_NATIVE_UCHAR, s.size(), s.data());
  H5Pclose(lcpl);
  ok = H5Fclose(file) >= 0 && ok;
  // On the disk before the rename, so that a crash leaves the old file or the new one.
  if (ok) {
    const int fd = ::open(tmp.c_str(), O_RDONLY);
    ok = fd >= 0 && ::fsync(fd) == 0;
    if (fd >= 0) ::close(fd);
  }
  std::error_code ec;
  if (ok) {
    fs::rename(tmp, path, ec);
    ok = !ec;
    if (ec) errno = ec.value();
  }
  if (!ok) {
    const int e = errno;
    fs::remove(tmp, ec);
    errno = e;
    sph::io::throwWriteError(path, "HDF5 write failed");
  }
  const int dir =
      ::open(fs::path(path).parent_path().empty() ? "." : fs::path(path).parent_path().c_str(),
             O_RDONLY | O_DIRECTORY);
  if (dir >= 0) {
    ::fsync(dir);  // the rename itself
    ::close(dir);
  }
}

namespace {
struct Visit {
  StateBag* bag;
  bool ok = true;
};

herr_t visitObject(hid_t file, const char* name, const H5O_info_t* info, void* op) {
  Visit& v = *static_cast<Visit*>(op);
  if (info->type != H5O_TYPE_DATASET) return 0;
  const hid_t d = H5Dopen2(file, name, H5P_DEFAULT);
  if (d < 0) return v.ok = false, -1;
  const hid_t space = H5Dget_space(d);
  const hid_t type = H5Dget_type(d);
  hsize_t n = 0;
  if (H5Sget_simple_extent_type(space) == H5S_SIMPLE) {
    if (H5Sget_simple_extent_ndims(space) != 1)
      v.ok = false;
    else
      H5Sget_simple_extent_dims(space, &n, nullptr);
  }
  const H5T_class_t cls = H5Tget_class(type);
  const std::size_t size = H5Tget_size(type);
  herr_t r = 0;
  if (v.ok && cls == H5T_FLOAT && size == 8) {
    auto& x = v.bag->reals[name];
    x.resize(n);
    if (n) r = H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, x.data());
  } else if (v.ok && cls == H5T_INTEGER && size == 8) {
    auto& x = v.bag->ints[name];
    x.resize(n);
    if (n) r = H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, x.data());
  } else if (v.ok && cls == H5T_INTEGER && size == 1) {
    auto& x = v.bag->texts[name];
    x.resize(n);
    if (n) r = H5Dread(d, H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, x.data());
  } else {
    v.ok = false;
  }
  if (r < 0) v.ok = false;
  H5Tclose(type);
  H5Sclose(space);
  H5Dclose(d);
  return v.ok ? 0 : -1;
}
}  // namespace

StateBag readStateBag(const std::string& path) {
  QuietHdf5 quiet;
  StateBag bag;
  bag.source = path;
  if (!std::filesystem::exists(path))
    throw Error(path + ": error: no such checkpoint file", Error::Kind::Input);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0)
    throw Error(path + ": error: not a checkpoint (cannot open it as HDF5)", Error::Kind::Input);
  Visit v{&bag};
  const herr_t r = H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_INC, visitObject, &v, H5O_INFO_BASIC);
  H5Fclose(file);
  if (r < 0 || !v.ok)
    throw Error(path + ": error: not a checkpoint written by sphfsi (unreadable contents)",
                Error::Kind::Input);
  return bag;
}

}  // namespace fsi
