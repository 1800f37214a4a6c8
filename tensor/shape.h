// Shapes, contiguous strides and NumPy broadcasting rules: the one place that knows how shapes combine.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace sfa {

using Shape = std::vector<int64_t>;
constexpr int kMaxDims = 6;

int64_t numel_of(const Shape& s);
std::string shape_str(const Shape& s);                 // "[2, 3]"
Shape contiguous_strides(const Shape& s);              // row-major, in elements
int normalize_dim(const char* op, int dim, int ndim);  // -1 → ndim-1; throws when out of range
void check_shape(const char* op, const Shape& s);      // ≤ kMaxDims, no negative sizes

// Broadcast two shapes (NumPy rules: align right, size-1 dims stretch); throws naming op and both shapes.
Shape broadcast_shapes(const char* op, const Shape& a, const Shape& b);
// Strides of `in` read as if it had shape `out` (0 on broadcast dims). `in` must broadcast to `out`.
std::vector<int64_t> broadcast_strides(const Shape& in, const Shape& out);

// A shape viewed as [outer, D, inner] around one dim (reductions and indexing along `dim`).
struct Around {
  int64_t outer = 1, D = 1, inner = 1;
};
Around around(const Shape& s, int dim);

}  // namespace sfa
