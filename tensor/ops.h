// The differentiable primitive ops. Every op checks its inputs (shape, dtype, indices) and throws
// std::invalid_argument / std::out_of_range with a message naming the op and the shapes involved.
// Binary elementwise ops broadcast NumPy-style; their gradients are summed back with `sum_to` (ops_reduce.cpp).
#pragma once
#include <vector>

#include "tensor/tensor.h"

namespace sfa {

// --- elementwise binary (broadcasting) ----------------------------------------------------------------------
Tensor add(const Tensor& a, const Tensor& b);
Tensor sub(const Tensor& a, const Tensor& b);
Tensor mul(const Tensor& a, const Tensor& b);
Tensor div(const Tensor& a, const Tensor& b);
Tensor pow(const Tensor& a, const Tensor& b);          // a^b, a > 0 where b is not an integer
Tensor maximum(const Tensor& a, const Tensor& b);      // gradient to a where a >= b, else to b
Tensor minimum(const Tensor& a, const Tensor& b);
// where(cond, a, b): a where cond != 0 else b; cond is any dtype, broadcast with a and b; no gradient to cond.
Tensor where(const Tensor& cond, const Tensor& a, const Tensor& b);

// scalar right-hand sides
Tensor add(const Tensor& a, double s);
Tensor mul(const Tensor& a, double s);
Tensor pow(const Tensor& a, double p);

// --- elementwise unary --------------------------------------------------------------------------------------
Tensor neg(const Tensor& x);
Tensor exp(const Tensor& x);
Tensor log(const Tensor& x);
Tensor sqrt(const Tensor& x);
Tensor abs(const Tensor& x);                           // gradient sign(x), 0 at 0 (as PyTorch)
Tensor clamp(const Tensor& x, double lo, double hi);   // gradient 1 inside [lo, hi], 0 outside
Tensor relu(const Tensor& x);
Tensor leaky_relu(const Tensor& x, double slope = 0.01);
Tensor sigmoid(const Tensor& x);
Tensor tanh(const Tensor& x);
Tensor softplus(const Tensor& x, double beta = 1.0, double threshold = 20.0);  // PyTorch's definition

// --- reductions ---------------------------------------------------------------------------------------------
// `dims` empty = all dims. Negative dims count from the end.
Tensor sum(const Tensor& x, std::vector<int> dims = {}, bool keepdim = false);
Tensor mean(const Tensor& x, std::vector<int> dims = {}, bool keepdim = false);
Tensor max(const Tensor& x, int dim, bool keepdim = false);  // gradient to the first maximal element
Tensor min(const Tensor& x, int dim, bool keepdim = false);
Tensor argmax(const Tensor& x, int dim, bool keepdim = false);  // int64, no gradient
Tensor softmax(const Tensor& x, int dim);
Tensor log_softmax(const Tensor& x, int dim);
// Sum `x` down to `shape` (the reverse of broadcasting `shape` up to x.shape()). Differentiable.
Tensor sum_to(const Tensor& x, const Shape& shape);
Tensor expand(const Tensor& x, const Shape& shape);  // broadcast to `shape` (a copy), gradient sum_to

// --- linear algebra -----------------------------------------------------------------------------------------
// a [.., n, k] @ b [.., k, m]; batch dims broadcast; a 2-d operand is shared by every batch (tensor/gemm.h).
Tensor matmul(const Tensor& a, const Tensor& b);

// --- shape --------------------------------------------------------------------------------------------------
Tensor reshape(const Tensor& x, Shape shape);   // a view (no copy); one -1 allowed
Tensor permute(const Tensor& x, const std::vector<int>& dims);
Tensor transpose(const Tensor& x, int d0, int d1);
Tensor unsqueeze(const Tensor& x, int dim);
Tensor squeeze(const Tensor& x, int dim);
Tensor concat(const std::vector<Tensor>& xs, int dim);
Tensor stack(const std::vector<Tensor>& xs, int dim);
Tensor narrow(const Tensor& x, int dim, int64_t start, int64_t length);  // a view when dim is the outermost
Tensor slice(const Tensor& x, int dim, int64_t start, int64_t end);      // narrow(x, dim, start, end - start)

// --- indexing (index tensors are int64; every index is range-checked) --------------------------------------
Tensor index_select(const Tensor& x, int dim, const Tensor& index);  // index 1-d
Tensor gather(const Tensor& x, int dim, const Tensor& index);        // PyTorch gather
// out = x with src added at index along dim (PyTorch scatter_add; index and src have the same shape).
Tensor scatter_add(const Tensor& x, int dim, const Tensor& index, const Tensor& src);

// --- operators ----------------------------------------------------------------------------------------------
inline Tensor operator+(const Tensor& a, const Tensor& b) { return add(a, b); }
inline Tensor operator-(const Tensor& a, const Tensor& b) { return sub(a, b); }
inline Tensor operator*(const Tensor& a, const Tensor& b) { return mul(a, b); }
inline Tensor operator/(const Tensor& a, const Tensor& b) { return div(a, b); }
inline Tensor operator-(const Tensor& a) { return neg(a); }
inline Tensor operator+(const Tensor& a, double s) { return add(a, s); }
inline Tensor operator-(const Tensor& a, double s) { return add(a, -s); }
inline Tensor operator*(const Tensor& a, double s) { return mul(a, s); }
inline Tensor operator/(const Tensor& a, double s) { return mul(a, 1.0 / s); }
inline Tensor operator*(double s, const Tensor& a) { return mul(a, s); }
inline Tensor operator+(double s, const Tensor& a) { return add(a, s); }
inline Tensor operator-(double s, const Tensor& a) { return add(neg(a), s); }
inline Tensor operator/(double s, const Tensor& a) { return mul(pow(a, -1.0), s); }

}  // namespace sfa
