// Thin RAII layer over the HDF5 C API (datasets, checkpoints): owned handles, the one HDF5 lock, typed attributes
// and gzip-chunked datasets. Every failure throws std::runtime_error naming the file and the object path. HDF5's own
// error printing is switched off (it would spill a stack trace on stderr for an ordinary "not an HDF5 file").
// Objects are created without modification times so that the same content always gives the same bytes.
#pragma once
#include <hdf5.h>

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace sfa::core::h5 {

class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  ~Handle() { reset(); }
  void reset();
  bool close();  // closes now; false when HDF5 reports an error (a write that could not be flushed)
  hid_t id() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

void silence_errors();

// Debian's HDF5 is the serial build (not thread-safe): every thread that calls into HDF5 while another may too
// (datagen's episode threads, the training loader beside checkpoint writes) holds this one lock around the calls.
std::mutex& hdf5_mutex();

Handle create_file(const std::string& path);       // truncates; HDF5 1.10 format (checksummed metadata)
Handle open_file_readonly(const std::string& path);  // throws "<path>: not a readable HDF5 file (truncated ...)"
bool has_object(hid_t loc, const std::string& name);
bool has_attribute(hid_t loc, const std::string& name);
Handle create_group(hid_t loc, const std::string& name, const std::string& file);
Handle open_group(hid_t loc, const std::string& name, const std::string& file);
std::vector<std::string> child_names(hid_t group, const std::string& file);  // sorted

// Attributes: scalars, strings, fixed arrays.
void write_attr(hid_t loc, const std::string& name, int64_t value);
void write_attr(hid_t loc, const std::string& name, double value);
void write_attr(hid_t loc, const std::string& name, const std::string& value);
void write_attr(hid_t loc, const std::string& name, const std::vector<float>& value);
int64_t read_int_attr(hid_t loc, const std::string& name, const std::string& where);
double read_double_attr(hid_t loc, const std::string& name, const std::string& where);
std::string read_string_attr(hid_t loc, const std::string& name, const std::string& where);
std::vector<float> read_float_array_attr(hid_t loc, const std::string& name, const std::string& where);

// Datasets: `dims` row-major; gzip + shuffle + Fletcher-32 checksum, chunked (contiguous when empty). T in {float, double, int8..int64,
// uint8..uint64}.
template <class T>
void write_dataset(hid_t loc, const std::string& name, const std::vector<T>& data, const std::vector<hsize_t>& dims,
                   const std::string& where);
// More values than any sfa dataset holds (v = 512 voxels x 6 features is 8e8): a read that declares more is a
// damaged file, refused before allocating.
inline constexpr hsize_t kMaxDatasetValues = hsize_t(1) << 31;

// Reads a dataset converting to T; `expected` gives the dims to enforce, -1 for any size on that axis. Returns
// the actual dims through `dims_out` when given. Shape or rank mismatch throws naming `where` and the dataset.
template <class T>
std::vector<T> read_dataset(hid_t loc, const std::string& name, const std::vector<int64_t>& expected,
                            const std::string& where, std::vector<hsize_t>* dims_out = nullptr);

}  // namespace sfa::core::h5
