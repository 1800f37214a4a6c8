#include "tensor/shape.h"

#include <stdexcept>

namespace sfa {

int64_t numel_of(const Shape& s) {
  int64_t n = 1;
  for (int64_t d : s) n *= d;
  return n;
}

std::string shape_str(const Shape& s) {
  std::string out = "[";
  for (size_t i = 0; i < s.size(); ++i) out += (i ? ", " : "") + std::to_string(s[i]);
  return out + "]";
}

Shape contiguous_strides(const Shape& s) {
  Shape st(s.size());
  int64_t acc = 1;
  for (int i = (int)s.size() - 1; i >= 0; --i) {
    st[i] = acc;
    acc *= s[i];
  }
  return st;
}

int normalize_dim(const char* op, int dim, int ndim) {
  const int d = dim < 0 ? dim + ndim : dim;
  if (d < 0 || d >= ndim)
    throw std::invalid_argument(std::string(op) + ": dim " + std::to_string(dim) + " out of range for a " +
                                std::to_string(ndim) + "-d tensor");
  return d;
}

void check_shape(const char* op, const Shape& s) {
  if ((int)s.size() > kMaxDims)
    throw std::invalid_argument(std::string(op) + ": shape " + shape_str(s) + " has more than " +
                                std::to_string(kMaxDims) + " dims");
  for (int64_t d : s)
    if (d < 0) throw std::invalid_argument(std::string(op) + ": negative size in shape " + shape_str(s));
}

Shape broadcast_shapes(const char* op, const Shape& a, const Shape& b) {
  const size_t n = std::max(a.size(), b.size());
  Shape out(n);
  for (size_t i = 0; i < n; ++i) {
    const int64_t da = i < n - a.size() ? 1 : a[i - (n - a.size())];
    const int64_t db = i < n - b.size() ? 1 : b[i - (n - b.size())];
    if (da != db && da != 1 && db != 1)
      throw std::invalid_argument(std::string(op) + ": shapes " + shape_str(a) + " and " + shape_str(b) +
                                  " are not broadcastable");
    out[i] = da == 1 ? db : da;
  }
  return out;
}

std::vector<int64_t> broadcast_strides(const Shape& in, const Shape& out) {
  std::vector<int64_t> st(out.size(), 0);
  const Shape cs = contiguous_strides(in);
  const size_t off = out.size() - in.size();
  for (size_t i = 0; i < in.size(); ++i) st[off + i] = in[i] == 1 ? 0 : cs[i];
  return st;
}

Around around(const Shape& s, int dim) {
  Around a;
  for (int d = 0; d < dim; ++d) a.outer *= s[d];
  a.D = s[dim];
  for (int d = dim + 1; d < (int)s.size(); ++d) a.inner *= s[d];
  return a;
}

}  // namespace sfa
