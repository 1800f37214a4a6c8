#include "nn/checkpoint.h"

#include <hdf5.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>
#include <vector>

#include "core/h5_file.h"

namespace sfa::nn {

namespace {

constexpr const char* kFormat = "sfa-checkpoint";

// The most specific message on HDF5's current error stack ("truncated file: eof = ...", ...).
std::string hdf5_detail() {
  std::string deepest;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* e, void* out) -> herr_t {
        if (n == 0 && e->desc) *static_cast<std::string*>(out) = e->desc;
        return 0;
      },
      &deepest);
  H5Eclear2(H5E_DEFAULT);
  return deepest.empty() ? "" : " (HDF5: " + deepest + ")";
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("checkpoint " + path + ": " + what + hdf5_detail());
}

using core::h5::Handle;

Handle checked(hid_t id, herr_t (*close)(hid_t), const std::string& path, const std::string& what) {
  if (id < 0) fail(path, what);
  return Handle(id, close);
}

hid_t file_type(DType d) {
  switch (d) {
    case DType::F32: return H5T_IEEE_F32LE;
    case DType::F64: return H5T_IEEE_F64LE;
    default: return H5T_STD_I64LE;
  }
}
hid_t memory_type(DType d) {
  switch (d) {
    case DType::F32: return H5T_NATIVE_FLOAT;
    case DType::F64: return H5T_NATIVE_DOUBLE;
    default: return H5T_NATIVE_INT64;
  }
}

// Untyped view of a tensor's elements (Tensor::data<T> checks T against the dtype).
void* raw(const Tensor& t) {
  Tensor h = t;
  return dispatch_all(t.dtype(), [&](auto tag) -> void* { return h.data<decltype(tag)>(); });
}

// ---- attributes -------------------------------------------------------------------------------------------

void write_string_attr(hid_t obj, const char* name, const std::string& value, const std::string& path) {
  Handle type = checked(H5Tcopy(H5T_C_S1), H5Tclose, path, "string type");
  H5Tset_size(type.id(), std::max<size_t>(value.size(), 1));
  H5Tset_strpad(type.id(), H5T_STR_NULLPAD);
  Handle space = checked(H5Screate(H5S_SCALAR), H5Sclose, path, "dataspace");
  Handle attr = checked(H5Acreate2(obj, name, type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose, path,
                      std::string("cannot create attribute ") + name);
  const std::string stored = value.empty() ? std::string(1, '\0') : value;
  if (H5Awrite(attr.id(), type.id(), stored.data()) < 0) fail(path, std::string("cannot write attribute ") + name);
}

template <class T>
void write_scalar_attr(hid_t obj, const char* name, T value, hid_t ftype, hid_t mtype, const std::string& path) {
  Handle space = checked(H5Screate(H5S_SCALAR), H5Sclose, path, "dataspace");
  Handle attr = checked(H5Acreate2(obj, name, ftype, space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose, path,
                      std::string("cannot create attribute ") + name);
  if (H5Awrite(attr.id(), mtype, &value) < 0) fail(path, std::string("cannot write attribute ") + name);
}

bool has_attr(hid_t obj, const char* name) { return H5Aexists(obj, name) > 0; }

// Fixed-length (ours) or variable-length (h5py's default) string attribute.
std::string read_string_attr(hid_t obj, const char* name, const std::string& path) {
  Handle attr = checked(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose, path, std::string("no attribute ") + name);
  Handle type = checked(H5Aget_type(attr.id()), H5Tclose, path, std::string("attribute ") + name);
  if (H5Tget_class(type.id()) != H5T_STRING) fail(path, std::string("attribute ") + name + " is not a string");
  if (H5Tis_variable_str(type.id()) > 0) {
    Handle mtype = checked(H5Tcopy(H5T_C_S1), H5Tclose, path, "string type");
    H5Tset_size(mtype.id(), H5T_VARIABLE);
    char* s = nullptr;
    if (H5Aread(attr.id(), mtype.id(), &s) < 0) fail(path, std::string("cannot read attribute ") + name);
    std::string out = s ? s : "";
    H5free_memory(s);
    return out;
  }
  const size_t n = H5Tget_size(type.id());
  std::vector<char> buf(n + 1, '\0');
  if (H5Aread(attr.id(), type.id(), buf.data()) < 0) fail(path, std::string("cannot read attribute ") + name);
  return std::string(buf.data(), strnlen(buf.data(), n));
}

template <class T>
T read_scalar_attr(hid_t obj, const char* name, hid_t mtype, const std::string& path) {
  Handle attr = checked(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose, path, std::string("no attribute ") + name);
  T v{};
  if (H5Aread(attr.id(), mtype, &v) < 0) fail(path, std::string("cannot read attribute ") + name + " as a number");
  return v;
}

// ---- datasets ---------------------------------------------------------------------------------------------

void write_tensor(hid_t group, const std::string& name, const Tensor& t, const std::string& path) {
  if (name.empty() || name.find('/') != std::string::npos)
    fail(path, "tensor name '" + name + "' is empty or contains '/'");
  std::vector<hsize_t> dims(t.shape().begin(), t.shape().end());
  Handle space = checked(dims.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple((int)dims.size(), dims.data(), nullptr),
                       H5Sclose, path, "dataspace for " + name);
  // One chunk per tensor with a Fletcher-32 checksum, so corrupted data is an error on reading, not silent
  // garbage (scalars and empty tensors cannot be chunked and are stored contiguously).
  Handle dcpl = checked(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, path, "dataset properties");
  if (!dims.empty() && t.numel() > 0) {
    if (H5Pset_chunk(dcpl.id(), (int)dims.size(), dims.data()) < 0 || H5Pset_fletcher32(dcpl.id()) < 0)
      fail(path, "cannot set up the checksum of " + name);
  }
  Handle ds = checked(H5Dcreate2(group, name.c_str(), file_type(t.dtype()), space.id(), H5P_DEFAULT, dcpl.id(),
                               H5P_DEFAULT),
                    H5Dclose, path, "cannot create dataset " + name);
  if (t.numel() > 0 && H5Dwrite(ds.id(), memory_type(t.dtype()), H5S_ALL, H5S_ALL, H5P_DEFAULT, raw(t)) < 0)
    fail(path, "cannot write dataset " + name);
}

// A dataset's shape and dtype as stored.
struct StoredInfo {
  Shape shape;
  DType dtype;
  bool supported = true;
};
StoredInfo stored_info(hid_t ds, const std::string& path, const std::string& name) {
  StoredInfo info;
  Handle space = checked(H5Dget_space(ds), H5Sclose, path, "dataspace of " + name);
  const int nd = H5Sget_simple_extent_ndims(space.id());
  if (nd < 0) fail(path, "dataspace of " + name);
  std::vector<hsize_t> dims(nd);
  H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr);
  info.shape.assign(dims.begin(), dims.end());
  Handle type = checked(H5Dget_type(ds), H5Tclose, path, "datatype of " + name);
  const H5T_class_t cls = H5Tget_class(type.id());
  const size_t size = H5Tget_size(type.id());
  if (cls == H5T_FLOAT && size == 4) info.dtype = DType::F32;
  else if (cls == H5T_FLOAT && size == 8) info.dtype = DType::F64;
  else if (cls == H5T_INTEGER && size == 8) info.dtype = DType::I64;
  else info.supported = false;
  if ((int)info.shape.size() > kMaxDims) info.supported = false;
  return info;
}

// Reads every dataset of a group into new tensors (names in byte order).
NamedTensors read_group(hid_t file, const char* gname, const std::string& path) {
  Handle group = checked(H5Gopen2(file, gname, H5P_DEFAULT), H5Gclose, path, std::string("no group ") + gname);
  // Tensors are stored uncompressed, so none can hold more bytes than the file: a larger declared shape is damage,
  // refused before allocating.
  hsize_t file_bytes = 0;
  if (H5Fget_filesize(file, &file_bytes) < 0) fail(path, "cannot get the file size");
  NamedTensors out;
  for (const std::string& name : core::h5::child_names(group.id(), path)) {
    Handle ds = checked(H5Dopen2(group.id(), name.c_str(), H5P_DEFAULT), H5Dclose, path,
                      std::string("cannot open ") + gname + "/" + name + " as a dataset");
    const StoredInfo info = stored_info(ds.id(), path, name);
    if (!info.supported)
      fail(path, std::string(gname) + "/" + name + " has an unsupported datatype or rank (float32/float64/int64, ≤ 6 dims)");
    hsize_t bytes = dtype_size(info.dtype);
    for (int64_t d : info.shape) bytes = d != 0 && bytes > file_bytes / hsize_t(d) ? file_bytes + 1 : bytes * hsize_t(d);
    if (bytes > file_bytes)
      fail(path, std::string(gname) + "/" + name + " declares shape " + shape_str(info.shape) + ", more data than the " +
                     std::to_string(file_bytes) + "-byte file holds (damaged file?)");
    Tensor t = Tensor::empty(info.shape, info.dtype);
    if (t.numel() > 0 && H5Dread(ds.id(), memory_type(info.dtype), H5S_ALL, H5S_ALL, H5P_DEFAULT, raw(t)) < 0)
      fail(path, std::string("cannot read ") + gname + "/" + name + " (corrupted or truncated file?)");
    out.emplace_back(name, t);
  }
  return out;
}

Handle open_checked(const std::string& path) {
  core::h5::silence_errors();
  if (access(path.c_str(), R_OK) != 0) fail(path, "cannot read the file (missing or no permission)");
  const htri_t is = H5Fis_hdf5(path.c_str());
  if (is == 0) fail(path, "not an HDF5 file");
  if (is < 0) fail(path, "cannot be read as HDF5 (truncated or corrupted?)");
  Handle file = checked(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, path,
                      "cannot open (truncated or corrupted HDF5 file?)");
  if (!has_attr(file.id(), "format") || read_string_attr(file.id(), "format", path) != kFormat)
    fail(path, std::string("not an sfa checkpoint (no format = \"") + kFormat + "\" attribute)");
  if (!has_attr(file.id(), "format_version")) fail(path, "has no format_version attribute");
  const int64_t version = read_scalar_attr<int64_t>(file.id(), "format_version", H5T_NATIVE_INT64, path);
  if (version != kCheckpointFormatVersion)
    fail(path, "format_version " + std::to_string(version) + ", this build reads version " +
                   std::to_string(kCheckpointFormatVersion));
  return file;
}

CheckpointMeta read_meta(hid_t file, const std::string& path) {
  CheckpointMeta m;
  m.config = has_attr(file, "config") ? read_string_attr(file, "config", path) : "";
  m.train_step = has_attr(file, "train_step") ? read_scalar_attr<int64_t>(file, "train_step", H5T_NATIVE_INT64, path) : -1;
  m.has_optimizer = H5Lexists(file, "optimizer", H5P_DEFAULT) > 0;
  return m;
}

std::string describe(const Tensor& t) { return std::string(dtype_name(t.dtype())) + " " + shape_str(t.shape()); }

}  // namespace

void save_checkpoint(const std::string& path, const Module& model, const CheckpointMeta& meta,
                     const Optimizer* optimizer) {
  core::h5::silence_errors();
  const std::string tmp = path + ".tmp-" + std::to_string(getpid());
  try {
    // The HDF5 1.10 file format checksums the metadata (attributes such as config and lr, object headers),
    // as Fletcher-32 does the tensors: damage anywhere is a read error, never a silently different value.
    Handle fapl = checked(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, path, "file access properties");
    if (H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_V110, H5F_LIBVER_LATEST) < 0)
      fail(path, "cannot select the HDF5 1.10 file format");
    Handle file = checked(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id()), H5Fclose, path,
                        "cannot create temporary file " + tmp);
    write_string_attr(file.id(), "format", kFormat, path);
    write_scalar_attr<int64_t>(file.id(), "format_version", kCheckpointFormatVersion, H5T_STD_I64LE, H5T_NATIVE_INT64, path);
    write_string_attr(file.id(), "config", meta.config, path);
    write_scalar_attr<int64_t>(file.id(), "train_step", meta.train_step, H5T_STD_I64LE, H5T_NATIVE_INT64, path);
    {
      Handle g = checked(H5Gcreate2(file.id(), "model", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, path, "group model");
      for (auto& [name, t] : model.named_parameters()) write_tensor(g.id(), name, t, path);
      for (auto& [name, t] : model.named_buffers()) write_tensor(g.id(), name, t, path);
    }
    if (optimizer) {
      Handle g = checked(H5Gcreate2(file.id(), "optimizer", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, path,
                       "group optimizer");
      write_string_attr(g.id(), "kind", optimizer->kind(), path);
      write_scalar_attr<double>(g.id(), "lr", optimizer->lr(), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, path);
      for (auto& [name, t] : optimizer->state()) write_tensor(g.id(), name, t, path);
    }
    if (H5Fflush(file.id(), H5F_SCOPE_GLOBAL) < 0) fail(path, "cannot flush " + tmp);
    if (!file.close()) fail(path, "cannot close the temporary file");
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw std::runtime_error("checkpoint " + path + ": cannot rename " + tmp + " to it: " + std::strerror(errno));
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
}

CheckpointMeta read_checkpoint_meta(const std::string& path) {
  Handle file = open_checked(path);
  return read_meta(file.id(), path);
}

CheckpointMeta load_checkpoint(const std::string& path, Module& model, Optimizer* optimizer) {
  Handle file = open_checked(path);
  const CheckpointMeta meta = read_meta(file.id(), path);
  if (H5Lexists(file.id(), "model", H5P_DEFAULT) <= 0) fail(path, "has no /model group");
  const NamedTensors stored = read_group(file.id(), "model", path);
  std::map<std::string, const Tensor*> by_name, source;
  for (auto& [n, t] : stored) by_name[n] = source[n] = &t;

  NamedTensors targets = model.named_parameters();
  for (auto& nb : model.named_buffers()) targets.push_back(nb);
  std::vector<std::string> problems;
  for (auto& [name, t] : targets) {
    auto it = by_name.find(name);
    if (it == by_name.end()) {
      problems.push_back("missing '" + name + "' (model has " + describe(t) + ")");
    } else {
      if (it->second->shape() != t.shape() || it->second->dtype() != t.dtype())
        problems.push_back("'" + name + "': file has " + describe(*it->second) + ", model has " + describe(t));
      by_name.erase(it);
    }
  }
  for (auto& [name, t] : by_name) problems.push_back("unexpected '" + name + "' (" + describe(*t) + ")");
  if (!problems.empty()) {
    std::string msg = "checkpoint " + path + ": does not match the model (" + std::to_string(problems.size()) +
                      " mismatches):";
    for (auto& p : problems) msg += "\n  " + p;
    throw std::invalid_argument(msg);
  }

  NamedTensors opt_state;
  double opt_lr = 0;
  if (optimizer) {
    if (!meta.has_optimizer) fail(path, "has no optimizer state (saved without an optimizer)");
    Handle g = checked(H5Gopen2(file.id(), "optimizer", H5P_DEFAULT), H5Gclose, path, "group optimizer");
    const std::string kind = read_string_attr(g.id(), "kind", path);
    if (kind != optimizer->kind())
      fail(path, "optimizer state is for '" + kind + "', the optimizer is '" + optimizer->kind() + "'");
    opt_lr = read_scalar_attr<double>(g.id(), "lr", H5T_NATIVE_DOUBLE, path);
    opt_state = read_group(file.id(), "optimizer", path);
  }
  // Everything is read and checked: now write into the live tensors.
  if (optimizer) {
    optimizer->load_state(opt_state, "checkpoint " + path + " /optimizer");
    optimizer->set_lr(opt_lr);
  }
  for (auto& [name, t] : targets) {
    std::memcpy(raw(t), raw(*source.at(name)), t.numel() * dtype_size(t.dtype()));
  }
  return meta;
}

}  // namespace sfa::nn
