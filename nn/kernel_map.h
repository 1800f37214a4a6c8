// Kernel maps of sparse convolution: for each kernel offset, the (input row, output row) pairs it connects.
//
// Sites are voxels (b, i, j, k) of a batch of D×H×W grids, identified by the packed key ((b·D + i)·H + j)·W + k;
// a level's sites are held sorted by key (row r of the features = the r-th smallest key). Offsets are numbered as
// the dense kernels' taps, t = (td·k + th)·k + tw, so a dense weight [out, in, k, k, k] maps onto the sparse
// weight [k³, in, out] tap by tap.
//  * submanifold_map(level, k): output sites = input sites; tap t connects input site o + (t − k/2) to output o
//    (neighbours outside the grid or inactive are skipped, as zero padding is in the dense conv).
//  * downsample_map(fine, coarse): kernel 2, stride 2; tap t = (i%2, j%2, k%2) connects fine site f to coarse
//    site f/2. Each fine site has exactly one pair, so the same map read backwards is the transposed conv
//    (coarse → the fine level's sites) and the 2×2×2 max pool.
// Within one tap every output row appears at most once and every input row at most once: the per-tap scatters
// of the convolution kernels never collide, so they parallelise over pairs without atomics. Within one tap the
// pairs are also sorted by both rows (the input key is the output key plus a fixed offset, or a child's key maps
// monotonically to its parent's): the kernels find the pairs of a block of rows by binary search. Within one tap the
// pairs are also sorted by both rows (the input key is the output key plus a fixed offset, or a child's key maps
// monotonically to its parent's): the kernels find the pairs of a block of rows by binary search.
#pragma once
#include <cstdint>
#include <vector>

namespace sfa::nn {

struct SiteGrid {
  int64_t batch = 1, d = 1, h = 1, w = 1;
  int64_t cells() const { return batch * d * h * w; }
  bool operator==(const SiteGrid& o) const { return batch == o.batch && d == o.d && h == o.h && w == o.w; }
};

struct KernelMap {
  int64_t taps = 0;                    // kernel volume k³
  int64_t in_rows = 0, out_rows = 0;   // sites of the input and output level
  std::vector<int64_t> begin;          // taps + 1: pairs of tap t are [begin[t], begin[t+1])
  std::vector<int32_t> in, out;        // the pairs
  int64_t identity_tap = -1;           // a tap whose pairs are (r, r) for every row (submanifold centre), or -1
  int64_t pairs(int64_t t) const { return begin[t + 1] - begin[t]; }
};

// Row of each key in `keys` (sorted, unique) found by a dense index grid when the grid has at most
// kDenseLookupCells cells, else by binary search; -1 where the key is absent.
class SiteLookup {
 public:
  static constexpr int64_t kDenseLookupCells = int64_t(1) << 24;
  SiteLookup(const std::vector<int64_t>& keys, const SiteGrid& grid);
  int64_t find(int64_t key) const;

 private:
  const std::vector<int64_t>& keys_;
  std::vector<int32_t> dense_;  // empty when the binary search is used
};

KernelMap submanifold_map(const std::vector<int64_t>& keys, const SiteGrid& grid, int64_t kernel);

// The coarse level of `fine` (kernel 2, stride 2): its grid (ceil of each extent / 2), sorted keys, and the map.
struct DownsampledLevel {
  SiteGrid grid;
  std::vector<int64_t> keys;
  KernelMap map;
};
DownsampledLevel downsample_level(const std::vector<int64_t>& fine_keys, const SiteGrid& fine_grid);

// The downsampling map from `fine_keys` to given coarse sites (a superset of their parents; coarse sites without
// a child get no pair): the map of a level created under a coarse one (nn/sparse_generative.h). Throws if a fine
// site's parent is not among `coarse_keys`.
KernelMap parent_map(const std::vector<int64_t>& fine_keys, const SiteGrid& fine_grid,
                     const std::vector<int64_t>& coarse_keys, const SiteGrid& coarse_grid);

}  // namespace sfa::nn
