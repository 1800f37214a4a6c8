#include "tensor/tensor.h"

#include <sys/mman.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <list>
#include <mutex>
#include <sstream>
#include <unordered_map>

#include "tensor/autograd.h"
#include "tensor/parallel.h"
#include "tensor/storage_bytes.h"

namespace sfa {

const char* dtype_name(DType d) {
  switch (d) {
    case DType::F32: return "float32";
    case DType::F64: return "float64";
    default: return "int64";
  }
}
size_t dtype_size(DType d) { return d == DType::F32 ? 4 : 8; }

namespace {
// Storage bytes alive now, the most since reset_storage_peak(), and the most ever (bounds the cache below).
std::atomic<int64_t> g_live_bytes{0}, g_peak_bytes{0}, g_high_water{0};
void raise_to(std::atomic<int64_t>& a, int64_t v) {
  int64_t cur = a.load(std::memory_order_relaxed);
  while (v > cur && !a.compare_exchange_weak(cur, v, std::memory_order_relaxed)) {
  }
}
}  // namespace

// A caching allocator for large buffers. Training repeats similar shapes every step, and a fresh multi-MB buffer
// from the system costs a page fault per 4 KB on first touch (measured ~20% of a Point Transformer block's time):
// freed buffers are kept and handed out again. Large buffers are mapped and unmapped directly (mmap), never taken
// from malloc's heap: a sparse net's buffers change size every step, and in glibc's heap those sizes left free
// holes no later request fitted (the paper aggregation trainer's RSS grew to 15.8 GB in 300 steps with under
// 0.9 GB of tensors alive; models/README.md). Sizes are rounded up to one of 8 classes per power of two (≤ 12.5 %
// slack) so a buffer serves the next step's slightly different size. The cache holds at most the most tensor bytes
// ever alive at once and at most SFA_ALLOC_CACHE_MB (default 2048); beyond that the least recently freed buffers
// are unmapped. Small buffers go straight to malloc.
namespace {
class BufferCache {
 public:
  static BufferCache& instance() {
    static BufferCache* cache = new BufferCache();  // never destroyed: buffers may be freed during exit
    return *cache;
  }
  void* allocate(size_t bytes) {
    if (bytes < kMinCached) return aligned(bytes);
    const size_t key = size_class(bytes);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = free_.find(key);
      if (it != free_.end() && !it->second.empty()) {
        auto entry = it->second.back();  // the most recently freed of this class: its pages are likeliest warm
        it->second.pop_back();
        void* p = entry->p;
        lru_.erase(entry);
        cached_ -= key;
        return p;
      }
    }
    void* p = map(key);
    if (!p) {  // out of memory: drop the cache and try once more
      trim(0);
      p = map(key);
    }
    return p;
  }
  void release(void* p, size_t bytes) {
    if (!p) return;
    if (bytes < kMinCached) return std::free(p);
    const size_t key = size_class(bytes);
    if (key > limit_) return unmap(p, key);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      lru_.push_front({key, p});
      free_[key].push_back(lru_.begin());
      cached_ += key;
    }
    // More than the most ever alive at once can never be handed out again before it is trimmed anyway.
    trim(std::min(limit_, static_cast<size_t>(g_high_water.load(std::memory_order_relaxed))));
  }
  int64_t cached() {
    std::lock_guard<std::mutex> lock(mutex_);
    return static_cast<int64_t>(cached_);
  }

 private:
  struct Entry {
    size_t key;
    void* p;
  };
  using Lru = std::list<Entry>;  // front = the most recently freed
  static constexpr size_t kMinCached = size_t(1) << 16;
  BufferCache() {
    if (const char* env = std::getenv("SFA_ALLOC_CACHE_MB")) limit_ = size_t(std::strtoull(env, nullptr, 10)) << 20;
  }
  // The smallest multiple of 2^(⌊log2 bytes⌋ − 3) and of the page size that holds `bytes`.
  static size_t size_class(size_t bytes) {
    const int top = 63 - __builtin_clzll(static_cast<unsigned long long>(bytes));
    const size_t step = std::max<size_t>(size_t(1) << (top - 3), 4096);
    return (bytes + step - 1) / step * step;
  }
  static void* aligned(size_t bytes) {
    const size_t rounded = (bytes + 63) / 64 * 64;  // aligned_alloc wants a multiple of the alignment, > 0
    return std::aligned_alloc(64, rounded > 0 ? rounded : 64);
  }
#if defined(__SANITIZE_ADDRESS__)
  // Under AddressSanitizer large buffers come from its malloc, so it checks them (it does not see into mmap).
  static void* map(size_t bytes) { return aligned(bytes); }
  static void unmap(void* p, size_t) { std::free(p); }
#else
  static void* map(size_t bytes) {  // page aligned, so 64-byte aligned
    void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    return p == MAP_FAILED ? nullptr : p;
  }
  static void unmap(void* p, size_t bytes) { munmap(p, bytes); }
#endif
  // Unmaps the least recently freed buffers until at most `limit` bytes are cached.
  void trim(size_t limit) {
    std::vector<Entry> drop;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      while (cached_ > limit) {
        const Entry e = lru_.back();
        auto& same = free_[e.key];  // its oldest entry is e: entries of a class are pushed in freeing order
        same.pop_front();
        lru_.pop_back();
        cached_ -= e.key;
        drop.push_back(e);
      }
    }
    for (const Entry& e : drop) unmap(e.p, e.key);
  }
  std::mutex mutex_;
  Lru lru_;
  std::unordered_map<size_t, std::deque<Lru::iterator>> free_;
  size_t cached_ = 0, limit_ = size_t(2048) << 20;
};
}  // namespace

Storage::Storage(size_t nbytes) : bytes(nbytes) {
  data = BufferCache::instance().allocate(nbytes);
  if (!data) throw std::bad_alloc();
  const int64_t live = g_live_bytes.fetch_add(static_cast<int64_t>(bytes), std::memory_order_relaxed) +
                       static_cast<int64_t>(bytes);
  raise_to(g_peak_bytes, live);
  raise_to(g_high_water, live);
}
Storage::~Storage() {
  BufferCache::instance().release(data, bytes);
  g_live_bytes.fetch_sub(static_cast<int64_t>(bytes), std::memory_order_relaxed);
}

StorageBytes storage_bytes() {
  StorageBytes b;
  b.live = g_live_bytes.load(std::memory_order_relaxed);
  b.peak = g_peak_bytes.load(std::memory_order_relaxed);
  b.cached = BufferCache::instance().cached();
  return b;
}
void reset_storage_peak() { g_peak_bytes.store(g_live_bytes.load(std::memory_order_relaxed), std::memory_order_relaxed); }

void check_defined(const char* op, const Tensor& t) {
  if (!t.defined()) throw std::invalid_argument(std::string(op) + ": undefined tensor");
}
void Tensor::check_defined(const char* what) const { sfa::check_defined(what, *this); }

void check_same_dtype(const char* op, const Tensor& a, const Tensor& b) {
  if (a.dtype() != b.dtype())
    throw std::invalid_argument(std::string(op) + ": dtype mismatch, " + dtype_name(a.dtype()) + " " +
                                shape_str(a.shape()) + " vs " + dtype_name(b.dtype()) + " " + shape_str(b.shape()));
}

// ---- factories --------------------------------------------------------------------------------------------

Tensor Tensor::empty(const Shape& shape, DType dtype) {
  check_shape("empty", shape);
  auto impl = std::make_shared<TensorImpl>();
  impl->storage = std::make_shared<Storage>(numel_of(shape) * dtype_size(dtype));
  impl->shape = shape;
  impl->dtype = dtype;
  return Tensor(std::move(impl));
}

Tensor Tensor::zeros(const Shape& shape, DType dtype) {
  Tensor t = empty(shape, dtype);
  std::memset(t.impl_->storage->data, 0, t.impl_->storage->bytes);
  return t;
}

Tensor Tensor::full(const Shape& shape, double value, DType dtype) {
  Tensor t = empty(shape, dtype);
  dispatch_all(dtype, [&](auto tag) {
    using T = decltype(tag);
    T* p = t.data<T>();
    const T v = static_cast<T>(value);
    parallel_for(t.numel(), kGrainSize, [&](int64_t b, int64_t e) {
      for (int64_t i = b; i < e; ++i) p[i] = v;
    });
  });
  return t;
}

Tensor Tensor::ones(const Shape& shape, DType dtype) { return full(shape, 1.0, dtype); }
Tensor Tensor::scalar(double value, DType dtype) { return full({}, value, dtype); }

template <class T>
Tensor Tensor::from_vector(const std::vector<T>& values, const Shape& shape) {
  if ((int64_t)values.size() != numel_of(shape))
    throw std::invalid_argument("from_vector: " + std::to_string(values.size()) + " values for shape " +
                                shape_str(shape));
  Tensor t = empty(shape, dtype_of<T>());
  std::memcpy(t.data<T>(), values.data(), values.size() * sizeof(T));
  return t;
}
template Tensor Tensor::from_vector<float>(const std::vector<float>&, const Shape&);
template Tensor Tensor::from_vector<double>(const std::vector<double>&, const Shape&);
template Tensor Tensor::from_vector<int64_t>(const std::vector<int64_t>&, const Shape&);

Tensor Tensor::arange(int64_t n, DType dtype) {
  Tensor t = empty({n}, dtype);
  dispatch_all(dtype, [&](auto tag) {
    using T = decltype(tag);
    T* p = t.data<T>();
    for (int64_t i = 0; i < n; ++i) p[i] = static_cast<T>(i);
  });
  return t;
}

// ---- metadata ---------------------------------------------------------------------------------------------

const Shape& Tensor::shape() const {
  check_defined("shape");
  return impl_->shape;
}
int64_t Tensor::size(int d) const { return shape()[normalize_dim("size", d, dim())]; }
int64_t Tensor::numel() const { return numel_of(shape()); }
DType Tensor::dtype() const {
  check_defined("dtype");
  return impl_->dtype;
}

std::string Tensor::str() const {
  if (!defined()) return "Tensor(undefined)";
  std::ostringstream os;
  os << "Tensor " << dtype_name(dtype()) << " " << shape_str(shape());
  if (numel() <= 16) {
    os << " {";
    for (int64_t i = 0; i < numel(); ++i)
      os << (i ? ", " : "")
         << dispatch_all(dtype(), [&](auto tag) { return (double)data<decltype(tag)>()[i]; });
    os << "}";
  }
  return os.str();
}

// ---- data -------------------------------------------------------------------------------------------------

template <class T>
T* Tensor::data() {
  check_defined("data");
  if (dtype_of<T>() != impl_->dtype)
    throw std::invalid_argument(std::string("data: tensor is ") + dtype_name(impl_->dtype) + ", requested " +
                                dtype_name(dtype_of<T>()));
  return static_cast<T*>(impl_->storage->data) + impl_->offset;
}
template <class T>
const T* Tensor::data() const {
  return const_cast<Tensor*>(this)->data<T>();
}
template <class T>
std::vector<T> Tensor::to_vector() const {
  const T* p = data<T>();
  return std::vector<T>(p, p + numel());
}
#define SFA_INSTANTIATE_DATA(T)                    \
  template T* Tensor::data<T>();                   \
  template const T* Tensor::data<T>() const;       \
  template std::vector<T> Tensor::to_vector<T>() const;
SFA_INSTANTIATE_DATA(float)
SFA_INSTANTIATE_DATA(double)
SFA_INSTANTIATE_DATA(int64_t)

double Tensor::item() const {
  if (numel() != 1)
    throw std::invalid_argument("item: tensor of shape " + shape_str(shape()) + " has " + std::to_string(numel()) +
                                " elements, not 1");
  return dispatch_all(dtype(), [&](auto tag) { return (double)data<decltype(tag)>()[0]; });
}

double Tensor::at(std::initializer_list<int64_t> idx) const {
  if ((int)idx.size() != dim())
    throw std::invalid_argument("at: " + std::to_string(idx.size()) + " indices for shape " + shape_str(shape()));
  int64_t lin = 0, d = 0;
  for (int64_t i : idx) {
    if (i < 0 || i >= shape()[d])
      throw std::out_of_range("at: index " + std::to_string(i) + " out of range for dim " + std::to_string(d) +
                              " of shape " + shape_str(shape()));
    lin = lin * shape()[d++] + i;
  }
  return dispatch_all(dtype(), [&](auto tag) { return (double)data<decltype(tag)>()[lin]; });
}

Tensor Tensor::to(DType dt) const {
  Tensor out = empty(shape(), dt);
  dispatch_all(dtype(), [&](auto src_tag) {
    using S = decltype(src_tag);
    dispatch_all(dt, [&](auto dst_tag) {
      using D = decltype(dst_tag);
      const S* s = data<S>();
      D* d = out.data<D>();
      parallel_for(numel(), kGrainSize, [&](int64_t b, int64_t e) {
        for (int64_t i = b; i < e; ++i) d[i] = static_cast<D>(s[i]);
      });
    });
  });
  return out;
}

Tensor Tensor::clone() const {
  Tensor out = empty(shape(), dtype());
  std::memcpy(out.impl_->storage->data, static_cast<const char*>(impl_->storage->data) +
                                            impl_->offset * dtype_size(dtype()),
              numel() * dtype_size(dtype()));
  return record_op("clone", out, {*this}, [](const Tensor& g) { return std::vector<Tensor>{g}; });
}

Tensor Tensor::detach() const {
  check_defined("detach");
  auto impl = std::make_shared<TensorImpl>();
  impl->storage = impl_->storage;
  impl->offset = impl_->offset;
  impl->shape = impl_->shape;
  impl->dtype = impl_->dtype;
  return Tensor(std::move(impl));
}

bool Tensor::shares_storage_with(const Tensor& o) const {
  return defined() && o.defined() && impl_->storage == o.impl_->storage;
}

// ---- autograd accessors -----------------------------------------------------------------------------------

bool Tensor::requires_grad() const { return defined() && impl_->requires_grad; }
bool Tensor::is_leaf() const { return defined() && !impl_->grad_fn; }

Tensor& Tensor::set_requires_grad(bool r) {
  check_defined("set_requires_grad");
  if (impl_->grad_fn)
    throw std::invalid_argument("set_requires_grad: only leaf tensors can be set (this one was made by " +
                                std::string(impl_->grad_fn->name) + "); use detach()");
  if (r && !is_floating()) throw std::invalid_argument("set_requires_grad: int64 tensors cannot require grad");
  impl_->requires_grad = r;
  return *this;
}

Tensor Tensor::grad() const {
  check_defined("grad");
  return impl_->grad;
}
void Tensor::zero_grad() {
  check_defined("zero_grad");
  impl_->grad = Tensor();
}
void Tensor::set_grad(const Tensor& g) {
  check_defined("set_grad");
  if (g.defined() && (g.shape() != shape() || g.dtype() != dtype()))
    throw std::invalid_argument("set_grad: gradient " + g.str() + " does not match tensor " + str());
  impl_->grad = g;
}
const std::shared_ptr<Node>& Tensor::grad_fn() const {
  check_defined("grad_fn");
  return impl_->grad_fn;
}

}  // namespace sfa
