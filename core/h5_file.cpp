#include "core/h5_file.h"

#include <algorithm>
#include <mutex>
#include <stdexcept>

#include "core/error.h"

namespace sfa::core::h5 {
namespace {

template <class T>
hid_t native_type();
template <> hid_t native_type<float>() { return H5T_NATIVE_FLOAT; }
template <> hid_t native_type<double>() { return H5T_NATIVE_DOUBLE; }
template <> hid_t native_type<int8_t>() { return H5T_NATIVE_INT8; }
template <> hid_t native_type<int16_t>() { return H5T_NATIVE_INT16; }
template <> hid_t native_type<int32_t>() { return H5T_NATIVE_INT32; }
template <> hid_t native_type<int64_t>() { return H5T_NATIVE_INT64; }
template <> hid_t native_type<uint8_t>() { return H5T_NATIVE_UINT8; }
template <> hid_t native_type<uint16_t>() { return H5T_NATIVE_UINT16; }
template <> hid_t native_type<uint32_t>() { return H5T_NATIVE_UINT32; }
template <> hid_t native_type<uint64_t>() { return H5T_NATIVE_UINT64; }

// Little-endian file types, so a file is the same on any machine.
template <class T>
hid_t file_type();
template <> hid_t file_type<float>() { return H5T_IEEE_F32LE; }
template <> hid_t file_type<double>() { return H5T_IEEE_F64LE; }
template <> hid_t file_type<int8_t>() { return H5T_STD_I8LE; }
template <> hid_t file_type<int16_t>() { return H5T_STD_I16LE; }
template <> hid_t file_type<int32_t>() { return H5T_STD_I32LE; }
template <> hid_t file_type<int64_t>() { return H5T_STD_I64LE; }
template <> hid_t file_type<uint8_t>() { return H5T_STD_U8LE; }
template <> hid_t file_type<uint16_t>() { return H5T_STD_U16LE; }
template <> hid_t file_type<uint32_t>() { return H5T_STD_U32LE; }
template <> hid_t file_type<uint64_t>() { return H5T_STD_U64LE; }

std::string file_name_of(hid_t loc) {
  const ssize_t n = H5Fget_name(loc, nullptr, 0);
  if (n <= 0) return "<hdf5>";
  std::string s(static_cast<size_t>(n) + 1, '\0');
  H5Fget_name(loc, s.data(), s.size());
  s.resize(static_cast<size_t>(n));
  return s;
}

Handle scalar_space() { return Handle(H5Screate(H5S_SCALAR), H5Sclose); }

Handle untimed_ocpl(hid_t cls) {
  Handle p(H5Pcreate(cls), H5Pclose);
  H5Pset_obj_track_times(p.id(), 0);
  return p;
}

void write_attr_raw(hid_t loc, const std::string& name, hid_t ftype, hid_t mtype, hid_t space, const void* data) {
  if (H5Aexists(loc, name.c_str()) > 0) H5Adelete(loc, name.c_str());
  Handle a(H5Acreate2(loc, name.c_str(), ftype, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid() || H5Awrite(a.id(), mtype, data) < 0) fail(file_name_of(loc), "cannot write attribute '" + name + "'");
}

Handle open_attr(hid_t loc, const std::string& name, const std::string& where) {
  if (H5Aexists(loc, name.c_str()) <= 0) fail(where, "attribute '" + name + "' is missing");
  Handle a(H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!a.valid()) fail(where, "cannot open attribute '" + name + "'");
  return a;
}

}  // namespace

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = -1;
  }
  return *this;
}

void Handle::reset() {
  if (id_ >= 0 && close_) close_(id_);
  id_ = -1;
}

bool Handle::close() {
  const hid_t id = id_;
  id_ = -1;
  return id < 0 || !close_ || close_(id) >= 0;
}

std::mutex& hdf5_mutex() {
  static std::mutex m;
  return m;
}

void silence_errors() {
  static std::once_flag once;
  std::call_once(once, [] { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); });
}

Handle create_file(const std::string& path) {
  silence_errors();
  Handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  H5Pset_obj_track_times(fcpl.id(), 0);  // the root group, too
  // The HDF5 1.10 file format checksums every metadata block (superblock, object headers with their attributes,
  // chunk indexes), so a damaged attribute is a read error instead of a silently different value.
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_V110, H5F_LIBVER_LATEST);
  Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.id(), fapl.id()), H5Fclose);
  if (!f.valid()) fail(path, "cannot create HDF5 file (directory missing or not writable?)");
  return f;
}

Handle open_file_readonly(const std::string& path) {
  silence_errors();
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    FILE* probe = std::fopen(path.c_str(), "rb");
    if (!probe) fail(path, "cannot open file (missing or unreadable)");
    std::fclose(probe);
    fail(path, "not a readable HDF5 file (truncated, corrupt, or not HDF5)");
  }
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.valid()) fail(path, "not a readable HDF5 file (truncated, corrupt, or not HDF5)");
  return f;
}

bool has_object(hid_t loc, const std::string& name) { return H5Lexists(loc, name.c_str(), H5P_DEFAULT) > 0; }
bool has_attribute(hid_t loc, const std::string& name) { return H5Aexists(loc, name.c_str()) > 0; }

Handle create_group(hid_t loc, const std::string& name, const std::string& file) {
  Handle gcpl = untimed_ocpl(H5P_GROUP_CREATE);
  Handle g(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, gcpl.id(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) fail(file, "cannot create group '" + name + "'");
  return g;
}

Handle open_group(hid_t loc, const std::string& name, const std::string& file) {
  if (!has_object(loc, name)) fail(file, "group '" + name + "' is missing");
  Handle g(H5Gopen2(loc, name.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) fail(file, "cannot open group '" + name + "' (file truncated or corrupt?)");
  return g;
}

// Native order, sorted here: HDF5 1.10's name-ordered calls (H5Lget_name_by_idx with H5_ITER_INC) first copy the
// links of a dense group into a table and, when a damaged file's stored link count exceeds the links found, free
// the table's never-written entries (ASan: a wild free in H5G__link_release_table, from the checkpoint mutation
// test). Native order walks the name B-tree and builds no table.
std::vector<std::string> child_names(hid_t group, const std::string& file) {
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
    try {
      static_cast<std::vector<std::string>*>(out)->emplace_back(name);
      return 0;
    } catch (...) {  // no exception may cross HDF5's C frames
      return -1;
    }
  };
  hsize_t next = 0;
  if (H5Literate(group, H5_INDEX_NAME, H5_ITER_NATIVE, &next, collect, &names) < 0)
    fail(file, "cannot list group (file truncated or corrupt?)");
  std::sort(names.begin(), names.end());  // byte order, as HDF5's name index (strcmp)
  return names;
}

void write_attr(hid_t loc, const std::string& name, int64_t value) {
  Handle s = scalar_space();
  write_attr_raw(loc, name, H5T_STD_I64LE, H5T_NATIVE_INT64, s.id(), &value);
}
void write_attr(hid_t loc, const std::string& name, double value) {
  Handle s = scalar_space();
  write_attr_raw(loc, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, s.id(), &value);
}
void write_attr(hid_t loc, const std::string& name, const std::string& value) {
  Handle s = scalar_space();
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.id(), std::max<size_t>(1, value.size()));
  H5Tset_strpad(t.id(), H5T_STR_NULLPAD);
  H5Tset_cset(t.id(), H5T_CSET_UTF8);
  std::string padded = value;
  padded.resize(std::max<size_t>(1, value.size()), '\0');
  write_attr_raw(loc, name, t.id(), t.id(), s.id(), padded.data());
}
void write_attr(hid_t loc, const std::string& name, const std::vector<float>& value) {
  const hsize_t n = value.size();
  Handle s(H5Screate_simple(1, &n, nullptr), H5Sclose);
  write_attr_raw(loc, name, H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, s.id(), value.data());
}

int64_t read_int_attr(hid_t loc, const std::string& name, const std::string& where) {
  Handle a = open_attr(loc, name, where);
  Handle t(H5Aget_type(a.id()), H5Tclose);
  if (H5Tget_class(t.id()) != H5T_INTEGER) fail(where, "attribute '" + name + "' is not an integer");
  int64_t v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_INT64, &v) < 0) fail(where, "cannot read attribute '" + name + "'");
  return v;
}

double read_double_attr(hid_t loc, const std::string& name, const std::string& where) {
  Handle a = open_attr(loc, name, where);
  Handle t(H5Aget_type(a.id()), H5Tclose);
  const H5T_class_t c = H5Tget_class(t.id());
  if (c != H5T_FLOAT && c != H5T_INTEGER) fail(where, "attribute '" + name + "' is not a number");
  double v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v) < 0) fail(where, "cannot read attribute '" + name + "'");
  return v;
}

std::string read_string_attr(hid_t loc, const std::string& name, const std::string& where) {
  Handle a = open_attr(loc, name, where);
  Handle t(H5Aget_type(a.id()), H5Tclose);
  if (H5Tget_class(t.id()) != H5T_STRING || H5Tis_variable_str(t.id()) > 0)
    fail(where, "attribute '" + name + "' is not a fixed-length string");
  const size_t size = H5Tget_size(t.id());
  std::string s(size, '\0');
  if (H5Aread(a.id(), t.id(), s.data()) < 0) fail(where, "cannot read attribute '" + name + "'");
  const size_t end = s.find('\0');
  if (end != std::string::npos) s.resize(end);
  return s;
}

std::vector<float> read_float_array_attr(hid_t loc, const std::string& name, const std::string& where) {
  Handle a = open_attr(loc, name, where);
  Handle s(H5Aget_space(a.id()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(s.id());
  std::vector<float> v(static_cast<size_t>(std::max<hssize_t>(0, n)));
  if (n > 0 && H5Aread(a.id(), H5T_NATIVE_FLOAT, v.data()) < 0) fail(where, "cannot read attribute '" + name + "'");
  return v;
}

template <class T>
void write_dataset(hid_t loc, const std::string& name, const std::vector<T>& data, const std::vector<hsize_t>& dims,
                   const std::string& where) {
  hsize_t total = 1;
  for (hsize_t d : dims) total *= d;
  if (total != data.size())
    fail(where, "dataset '" + name + "': " + std::to_string(data.size()) + " values for shape of " +
                    std::to_string(total));
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  Handle dcpl = untimed_ocpl(H5P_DATASET_CREATE);
  if (total > 0) {
    // One chunk per dataset up to ~1 MiB of values (per-step arrays are small); rows split beyond that.
    std::vector<hsize_t> chunk = dims;
    const hsize_t row = total / std::max<hsize_t>(1, dims[0]);
    chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(dims[0], (1u << 18) / std::max<hsize_t>(1, row)));
    H5Pset_chunk(dcpl.id(), static_cast<int>(chunk.size()), chunk.data());
    H5Pset_shuffle(dcpl.id());
    H5Pset_deflate(dcpl.id(), 4);
    H5Pset_fletcher32(dcpl.id());  // a checksum of each stored chunk: damaged data is a read error
  }
  Handle ds(H5Dcreate2(loc, name.c_str(), file_type<T>(), space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT),
            H5Dclose);
  if (!ds.valid()) fail(where, "cannot create dataset '" + name + "'");
  if (total > 0 && H5Dwrite(ds.id(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    fail(where, "cannot write dataset '" + name + "' (disk full?)");
}

template <class T>
std::vector<T> read_dataset(hid_t loc, const std::string& name, const std::vector<int64_t>& expected,
                            const std::string& where, std::vector<hsize_t>* dims_out) {
  if (!has_object(loc, name)) fail(where, "dataset '" + name + "' is missing");
  Handle ds(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) fail(where, "cannot open dataset '" + name + "' (file truncated or corrupt?)");
  Handle space(H5Dget_space(ds.id()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.id());
  std::vector<hsize_t> dims(static_cast<size_t>(std::max(0, rank)));
  if (rank > 0) H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr);
  auto shape = [](const auto& d) {
    std::string s = "[";
    for (size_t i = 0; i < d.size(); ++i) s += (i ? ", " : "") + (d[i] < 0 ? std::string("*") : std::to_string(d[i]));
    return s + "]";
  };
  bool ok = dims.size() == expected.size();
  for (size_t i = 0; ok && i < dims.size(); ++i) ok = expected[i] < 0 || static_cast<int64_t>(dims[i]) == expected[i];
  if (!ok) {
    std::vector<int64_t> actual(dims.begin(), dims.end());
    fail(where, "dataset '" + name + "' has shape " + shape(actual) + ", expected " + shape(expected));
  }
  hsize_t total = 1;
  for (hsize_t d : dims) total = d != 0 && total > kMaxDatasetValues / d ? kMaxDatasetValues + 1 : total * d;
  if (total > kMaxDatasetValues)
    fail(where, "dataset '" + name + "' declares more than " + std::to_string(kMaxDatasetValues) +
                    " values (file damaged?)");
  std::vector<T> out(total);
  if (total > 0 && H5Dread(ds.id(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail(where, "cannot read dataset '" + name + "' (file truncated or corrupt?)");
  if (dims_out) *dims_out = dims;
  return out;
}

#define SFA_H5_INSTANTIATE(T)                                                                                     \
  template void write_dataset<T>(hid_t, const std::string&, const std::vector<T>&, const std::vector<hsize_t>&,  \
                                 const std::string&);                                                            \
  template std::vector<T> read_dataset<T>(hid_t, const std::string&, const std::vector<int64_t>&,                \
                                          const std::string&, std::vector<hsize_t>*);
SFA_H5_INSTANTIATE(float)
SFA_H5_INSTANTIATE(double)
SFA_H5_INSTANTIATE(int8_t)
SFA_H5_INSTANTIATE(int16_t)
SFA_H5_INSTANTIATE(int32_t)
SFA_H5_INSTANTIATE(int64_t)
SFA_H5_INSTANTIATE(uint8_t)
SFA_H5_INSTANTIATE(uint16_t)
SFA_H5_INSTANTIATE(uint32_t)
SFA_H5_INSTANTIATE(uint64_t)
#undef SFA_H5_INSTANTIATE

}  // namespace sfa::core::h5
