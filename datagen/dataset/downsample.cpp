#include "datagen/dataset/downsample.h"

#include <algorithm>
#include <array>
#include <numeric>
#include <stdexcept>
#include <string>

namespace sfa::datagen::dataset {

SparseVolume downsample_volume(const SparseVolume& in, int factor) {
  if (factor < 1 || in.resolution % factor != 0)
    throw std::invalid_argument("downsample: factor " + std::to_string(factor) + " does not divide resolution " +
                                std::to_string(in.resolution));
  if (factor == 1) return in;
  const bool labels = !in.labels.empty() || in.features.empty();
  const int64_t coarse_res = in.resolution / factor;
  const size_t m = in.size();
  std::vector<int64_t> coarse(m);
  for (size_t i = 0; i < m; ++i)
    coarse[i] = ((in.ijk[3 * i] / factor) * coarse_res + in.ijk[3 * i + 1] / factor) * coarse_res +
                in.ijk[3 * i + 2] / factor;
  std::vector<size_t> order(m);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return coarse[a] < coarse[b]; });

  SparseVolume out;
  out.resolution = static_cast<int>(coarse_res);
  for (size_t begin = 0; begin < m;) {
    size_t end = begin;
    while (end < m && coarse[order[end]] == coarse[order[begin]]) ++end;
    const int64_t c = coarse[order[begin]];
    out.ijk.push_back(static_cast<uint16_t>(c / (coarse_res * coarse_res)));
    out.ijk.push_back(static_cast<uint16_t>((c / coarse_res) % coarse_res));
    out.ijk.push_back(static_cast<uint16_t>(c % coarse_res));
    if (labels) {
      std::array<int, 256> votes{};
      for (size_t r = begin; r < end; ++r) ++votes[in.labels[order[r]]];
      int best = 0;
      for (int l = 1; l < 256; ++l)
        if (votes[l] >= votes[best] && votes[l] > 0) best = l;
      out.labels.push_back(static_cast<uint8_t>(best));
    } else {
      std::array<double, kVoxelChannels> sum{};
      for (size_t r = begin; r < end; ++r)
        for (int ch = 1; ch < kVoxelChannels; ++ch) sum[ch] += in.features[order[r] * kVoxelChannels + ch];
      out.features.push_back(1.0f);
      for (int ch = 1; ch < kVoxelChannels; ++ch)
        out.features.push_back(static_cast<float>(sum[ch] / static_cast<double>(end - begin)));
    }
    begin = end;
  }
  return out;
}

}  // namespace sfa::datagen::dataset
