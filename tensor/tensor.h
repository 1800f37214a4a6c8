// Tensor: a handle to a contiguous n-d array (≤ 6 dims) of float32, float64 or int64 whose storage may be shared
// between views (reshape, narrow on dim 0). Float tensors take part in reverse-mode autograd (tensor/autograd.h);
// int64 tensors are indices for gather/scatter and never carry gradients.
#pragma once
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tensor/shape.h"

namespace sfa {

enum class DType : uint8_t { F32, F64, I64 };
const char* dtype_name(DType d);
size_t dtype_size(DType d);
template <class T> constexpr DType dtype_of();
template <> constexpr DType dtype_of<float>() { return DType::F32; }
template <> constexpr DType dtype_of<double>() { return DType::F64; }
template <> constexpr DType dtype_of<int64_t>() { return DType::I64; }

// A flat, 64-byte aligned buffer. Views share one Storage through shared_ptr.
struct Storage {
  explicit Storage(size_t bytes);
  ~Storage();
  Storage(const Storage&) = delete;
  Storage& operator=(const Storage&) = delete;
  void* data = nullptr;
  size_t bytes = 0;
};

struct Node;
struct TensorImpl;

class Tensor {
 public:
  Tensor() = default;  // undefined tensor (e.g. "no gradient")
  explicit Tensor(std::shared_ptr<TensorImpl> impl) : impl_(std::move(impl)) {}

  // --- factories -------------------------------------------------------------------------------------------
  static Tensor empty(const Shape& shape, DType dtype = DType::F32);  // uninitialised
  static Tensor zeros(const Shape& shape, DType dtype = DType::F32);
  static Tensor ones(const Shape& shape, DType dtype = DType::F32);
  static Tensor full(const Shape& shape, double value, DType dtype = DType::F32);
  static Tensor scalar(double value, DType dtype = DType::F32);  // 0-d
  template <class T>
  static Tensor from_vector(const std::vector<T>& values, const Shape& shape);
  static Tensor arange(int64_t n, DType dtype = DType::I64);

  // --- metadata --------------------------------------------------------------------------------------------
  bool defined() const { return impl_ != nullptr; }
  const Shape& shape() const;
  int dim() const { return (int)shape().size(); }
  int64_t size(int d) const;  // negative d counts from the end
  int64_t numel() const;
  DType dtype() const;
  bool is_floating() const { return dtype() != DType::I64; }
  std::string str() const;  // "Tensor f32 [2, 3]" (+ values when small), for messages and debugging

  // --- data ------------------------------------------------------------------------------------------------
  template <class T> T* data();              // throws when T does not match dtype()
  template <class T> const T* data() const;
  template <class T> std::vector<T> to_vector() const;
  double item() const;                        // the value of a one-element tensor
  double at(std::initializer_list<int64_t> idx) const;  // bounds-checked element read (tests, debugging)
  Tensor to(DType dtype) const;               // copy with conversion (detached)
  Tensor clone() const;                       // deep copy, differentiable
  Tensor detach() const;                      // shares storage, no graph
  bool shares_storage_with(const Tensor& other) const;

  // --- autograd --------------------------------------------------------------------------------------------
  bool requires_grad() const;
  Tensor& set_requires_grad(bool r = true);   // leaves only; float dtypes only
  bool is_leaf() const;
  Tensor grad() const;                        // accumulated gradient of a leaf (undefined until backward)
  void zero_grad();                           // drop the accumulated gradient
  void set_grad(const Tensor& g);
  // Reverse-mode sweep from this tensor. `grad` defaults to 1 for a one-element tensor. Frees the graph.
  void backward(const Tensor& grad = Tensor()) const;
  const std::shared_ptr<Node>& grad_fn() const;

  TensorImpl* impl() const { return impl_.get(); }
  const std::shared_ptr<TensorImpl>& impl_ptr() const { return impl_; }

 private:
  void check_defined(const char* what) const;
  std::shared_ptr<TensorImpl> impl_;
};

struct TensorImpl {
  std::shared_ptr<Storage> storage;
  int64_t offset = 0;  // in elements
  Shape shape;
  DType dtype = DType::F32;
  bool requires_grad = false;
  std::shared_ptr<Node> grad_fn;     // producer; null for leaves
  std::shared_ptr<Node> accumulate;  // a leaf's gradient sink, created on first use
  Tensor grad;
};

// Dispatch on a floating dtype: dispatch_float(t.dtype(), "op", [&](auto tag){ using T = decltype(tag); ... })
template <class F>
decltype(auto) dispatch_float(DType d, const char* op, F&& f) {
  switch (d) {
    case DType::F32: return f(float{});
    case DType::F64: return f(double{});
    default: throw std::invalid_argument(std::string(op) + ": needs a float32/float64 tensor, got int64");
  }
}
template <class F>
decltype(auto) dispatch_all(DType d, F&& f) {
  switch (d) {
    case DType::F32: return f(float{});
    case DType::F64: return f(double{});
    default: return f(int64_t{});
  }
}

// Throws "<op>: dtype mismatch, <a> vs <b>" when the dtypes differ.
void check_same_dtype(const char* op, const Tensor& a, const Tensor& b);
void check_defined(const char* op, const Tensor& t);

}  // namespace sfa
