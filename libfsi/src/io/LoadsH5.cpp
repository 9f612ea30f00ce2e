#include <hdf5.h>

#include <fsi/Error.hpp>
#include <fsi/LoadsH5.hpp>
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

struct LoadsH5::Impl {
  std::string path;
  hid_t file = -1, dset = -1;
  hsize_t rows = 0, cols = 0;

  void check(bool ok, const char* what) const {
    if (!ok) sph::io::throwWriteError(path, std::string("HDF5 ") + what + " failed");
  }
  ~Impl() {
    if (dset >= 0) H5Dclose(dset);
    if (file >= 0) H5Fclose(file);
  }
};

LoadsH5::LoadsH5(const std::string& path, const std::vector<std::string>& columns)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.path = path;
  I.cols = columns.size() + 1;
  I.file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  I.check(I.file >= 0, "H5Fcreate");
  const hsize_t dims[2] = {0, I.cols}, maxdims[2] = {H5S_UNLIMITED, I.cols};
  const hsize_t chunk[2] = {256, I.cols};
  const hid_t space = H5Screate_simple(2, dims, maxdims);
  const hid_t props = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_obj_track_times(props, 0);  // no modification time: same run, same bytes
  H5Pset_chunk(props, 2, chunk);
  I.dset = H5Dcreate2(I.file, "loads", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, props, H5P_DEFAULT);
  H5Pclose(props);
  H5Sclose(space);
  I.check(I.dset >= 0, "H5Dcreate2");
  std::string names = "t";
  for (const auto& c : columns) names += "," + c;
  const hid_t str = H5Tcopy(H5T_C_S1);
  H5Tset_size(str, names.size());
  const hid_t aspace = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(I.dset, "columns", str, aspace, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t w = H5Awrite(attr, str, names.c_str());
  H5Aclose(attr);
  H5Sclose(aspace);
  H5Tclose(str);
  I.check(w >= 0, "writing the columns attribute");
}

LoadsH5::LoadsH5(const std::string& path, const std::vector<std::string>& columns,
                 std::uint64_t rows)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.path = path;
  I.cols = columns.size() + 1;
  auto fail = [&](const std::string& why) {
    throw sph::io::WriteError("cannot resume " + path + ": " + why);
  };
  std::vector<std::string> had;
  std::vector<std::vector<double>> old;
  try {
    readLoadsH5(path, had, old);
  } catch (const Error& e) {
    fail(e.what());
  }
  std::vector<std::string> want{"t"};
  want.insert(want.end(), columns.begin(), columns.end());
  if (had != want) fail("its columns are not this case's");
  if (old.size() < rows)
    fail("it has " + std::to_string(old.size()) + " rows, the checkpoint " + std::to_string(rows));
  I.file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  I.check(I.file >= 0, "H5Fopen");
  I.dset = H5Dopen2(I.file, "loads", H5P_DEFAULT);
  I.check(I.dset >= 0, "H5Dopen2");
  I.rows = rows;
  const hsize_t dims[2] = {I.rows, I.cols};
  I.check(H5Dset_extent(I.dset, dims) >= 0, "H5Dset_extent");
  I.check(H5Fflush(I.file, H5F_SCOPE_LOCAL) >= 0, "H5Fflush");
}

LoadsH5::~LoadsH5() = default;

std::uint64_t LoadsH5::rows() const { return impl_->rows; }

const std::string& LoadsH5::path() const { return impl_->path; }

void LoadsH5::truncate(std::uint64_t rows) {
  Impl& I = *impl_;
  if (rows == I.rows) return;
  if (rows > I.rows) throw Error("HDF5 loads file " + I.path + ": cannot truncate beyond its end");
  const hsize_t dims[2] = {rows, I.cols};
  I.check(H5Dset_extent(I.dset, dims) >= 0, "H5Dset_extent");
  I.check(H5Fflush(I.file, H5F_SCOPE_LOCAL) >= 0, "H5Fflush");
  I.rows = rows;
}

void LoadsH5::append(double t, const std::vector<double>& values) {
  Impl& I = *impl_;
  if (values.size() + 1 != I.cols) throw Error("HDF5 loads file " + I.path + ": wrong row length");
  std::vector<double> row{t};
  row.insert(row.end(), values.begin(), values.end());
  sph::io::beforeWrite(I.path);
  const hsize_t newdims[2] = {I.rows + 1, I.cols};
  I.check(H5Dset_extent(I.dset, newdims) >= 0, "H5Dset_extent");
  const hid_t fspace = H5Dget_space(I.dset);
  const hsize_t start[2] = {I.rows, 0}, count[2] = {1, I.cols};
  H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, count, nullptr);
  const hid_t mspace = H5Screate_simple(2, count, nullptr);
  const herr_t w = H5Dwrite(I.dset, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, row.data());
  H5Sclose(mspace);
  H5Sclose(fspace);
  I.check(w >= 0, "H5Dwrite");
  I.check(H5Fflush(I.file, H5F_SCOPE_LOCAL) >= 0, "H5Fflush");
  ++I.rows;
}

void readLoadsH5(const std::string& path, std::vector<std::string>& columns,
                 std::vector<std::vector<double>>& rows) {
  auto fail = [&](const char* what) {
    throw Error(path + ": error: not a load history written by sphfsi (" + what + ")");
  };
  H5E_auto2_t handler = nullptr;
  void* data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &handler, &data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported here, not printed
  struct Restore {
    H5E_auto2_t h;
    void* d;
    ~Restore() { H5Eset_auto2(H5E_DEFAULT, h, d); }
  } restore{handler, data};
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) fail("cannot open it as HDF5");
  const hid_t dset = H5Dopen2(file, "loads", H5P_DEFAULT);
  if (dset < 0) {
    H5Fclose(file);
    fail("no dataset 'loads'");
  }
  const hid_t space = H5Dget_space(dset);
  hsize_t dims[2] = {0, 0};
  const bool twoD = H5Sget_simple_extent_ndims(space) == 2;
  if (twoD) H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  std::vector<double> all(dims[0] * dims[1]);
  const bool read = twoD && (all.empty() || H5Dread(dset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL,
                                                    H5P_DEFAULT, all.data()) >= 0);
  std::string names;
  const hid_t attr = H5Aopen(dset, "columns", H5P_DEFAULT);
  if (attr >= 0) {
    const hid_t type = H5Aget_type(attr);
    names.resize(H5Tget_size(type));
    H5Aread(attr, type, names.data());
    H5Tclose(type);
    H5Aclose(attr);
  }
  H5Dclose(dset);
  H5Fclose(file);
  if (!read) fail("the dataset 'loads' cannot be read as a table of numbers");
  columns.clear();
  std::size_t start = 0;
  while (start <= names.size()) {
    const std::size_t comma = names.find(',', start);
    columns.push_back(names.substr(start, comma == std::string::npos ? comma : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (columns.size() != dims[1] || columns.front() != "t") fail("its columns attribute");
  rows.assign(dims[0], std::vector<double>(dims[1]));
  for (hsize_t r = 0; r < dims[0]; ++r)
    for (hsize_t c = 0; c < dims[1]; ++c) rows[r][c] = all[r * dims[1] + c];
}

}  // namespace fsi
