// Sparse-convolution benchmark on real V_t volumes of a datagen file (run through `scripts/bench.sh sparse`):
//   build/bench/bench_sparse --conv --data x.h5 --res 48|96 [--cin 32 --cout 32] [--reps 5] [--threads 2]
//     one 3x3x3 conv (bias) forward + backward through autograd on the occupied voxels of V_1 of episode 0:
//     sparse (submanifold_conv3d) and sfa dense (nn::conv3d over the zero-filled grid). Prints
//     `sites=<m> occupancy=<m / v³> sparse_s=<best> map_s=<kernel-map build> dense_s=<best> cpu_sparse_s=..`.
//   build/bench/bench_sparse --train aggregation|joint --data x.h5 --preset configs/models/paper.yaml [--reps 2]
//     one training step (forward, the trainer's loss, backward, AdamW) on batch 1 built from the file (steps 0→1 of
//     episode 0), dense and sparse backends of the same preset (`--only dense|sparse`: one of them). Prints
//     `dense_s=.. sparse_s=.. cpu_dense_s=.. cpu_sparse_s=.. occupied=..`, then `# checksum dense=.. sparse=..`: a
//     hash of the parameters after the steps (the same across two builds = bit-identical training).
//   build/bench/bench_sparse --coverage --data x.h5 [--res 48]
//     over every move t-1 -> t of the file: the share of H_t^gt's non-free voxels that lie on the aggregation net's
//     sparse sites (H_{t-1}^gt not free ∪ V_{t-1} ∪ V_t, models/sparse_sites.h) for site margins 0..3, and the
//     sites' share of the grid, and the share of the moved part's H_t^gt voxels (the joint net's supervised voxels)
//     on the joint net's sites (V_{t-1} ∪ V_t). Prints `margin=<r> coverage=.. sites_per_voxel=..
//     joint_part_coverage=..` per margin.
// The dataset's volumes are downsampled at read time when its resolution is a multiple of --res.
#include <omp.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>

#include "datagen/dataset/reader.h"
#include "bench/bench_clock.h"
#include "models/model_io.h"
#include "models/sparse_sites.h"
#include "models/record_input.h"
#include "models/voxel_volume.h"
#include "nn/conv.h"
#include "nn/optim.h"
#include "nn/sparse_conv.h"
#include "tensor/ops.h"
#include "train/losses.h"

using namespace sfa;
using Clock = std::chrono::steady_clock;
using bench::process_cpu_seconds;

namespace {

struct Timing {
  double wall = 1e30, cpu = 1e30;
};
// Best of `reps` after one warm-up.
Timing best_of(int64_t reps, const std::function<void()>& f) {
  f();
  Timing t;
  for (int64_t r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    const double c0 = process_cpu_seconds();
    f();
    t.wall = std::min(t.wall, std::chrono::duration<double>(Clock::now() - t0).count());
    t.cpu = std::min(t.cpu, process_cpu_seconds() - c0);
  }
  return t;
}

Tensor uniform(const Shape& s, nn::Rng& rng) {
  Tensor t = Tensor::empty(s);
  nn::uniform_(t, -1, 1, rng);
  return t;
}

datagen::dataset::DatasetReader open_at(const std::string& path, int64_t res) {
  datagen::dataset::DatasetReader probe(path);
  const int stored = probe.header().resolution;
  if (stored % res != 0) {
    std::fprintf(stderr, "sfa: error: %s: resolution %d is not a multiple of --res %lld\n", path.c_str(), stored,
                 static_cast<long long>(res));
    std::exit(1);
  }
  return datagen::dataset::DatasetReader(path, static_cast<int>(stored / res));
}

int run_conv(const std::string& data, int64_t res, int64_t cin, int64_t cout, int64_t reps) {
  const auto reader = open_at(data, res);
  const Tensor v1 = models::record_voxels(reader.read_step(0, 1).voxels);
  const Tensor mask = reshape(narrow(v1, 0, 0, 1), {1, res, res, res});
  std::shared_ptr<const nn::SparseLevel> level = nn::SparseLevel::from_mask(mask);
  nn::Rng rng(1);
  const Tensor w = uniform({cout, cin, 3, 3, 3}, rng), b = uniform({cout}, rng);
  const Tensor ws = nn::to_sparse_weight(w, false);
  const Tensor fs = uniform({level->rows(), cin}, rng);
  const Tensor xd = nn::to_dense({level, fs});
  const Tensor gys = uniform({level->rows(), cout}, rng), gyd = uniform({1, cout, res, res, res}, rng);
  auto leaf = [](const Tensor& t) { return t.detach().set_requires_grad(true); };
  Tensor fl = leaf(fs), wl = leaf(ws), bl = leaf(b), xl = leaf(xd), wdl = leaf(w), bdl = leaf(b.clone());
  const Timing map = best_of(reps, [&] {
    level = std::make_shared<const nn::SparseLevel>(level->grid(), level->keys());
    level->submanifold(3);
  });
  const Timing sparse = best_of(reps, [&] {
    fl.zero_grad(), wl.zero_grad(), bl.zero_grad();
    nn::submanifold_conv3d({level, fl}, wl, bl, 3).features.backward(gys);
  });
  const Timing dense = best_of(reps, [&] {
    xl.zero_grad(), wdl.zero_grad(), bdl.zero_grad();
    nn::conv3d(xl, wdl, bdl, 1, 1).backward(gyd);
  });
  std::printf("sites=%lld occupancy=%.4f sparse_s=%.5f map_s=%.5f dense_s=%.5f cpu_sparse_s=%.5f cpu_dense_s=%.5f\n",
              static_cast<long long>(level->rows()), double(level->rows()) / double(res * res * res), sparse.wall,
              map.wall, dense.wall, sparse.cpu, dense.cpu);
  return 0;
}

int run_train(const std::string& data, const std::string& net, const std::string& preset_path, int64_t reps,
              const std::string& only) {
  const models::ModelPreset preset = models::load_model_preset(preset_path);
  models::ModelConfig cfg = net == "joint" ? preset.joint : preset.aggregation;
  const int64_t v = cfg.grid.resolution;
  const auto reader = open_at(data, v);
  const auto s0 = reader.read_step(0, 0), s1 = reader.read_step(0, 1);
  const Tensor v0 = unsqueeze(models::record_voxels(s0.voxels), 0), v1 = unsqueeze(models::record_voxels(s1.voxels), 0);
  Tensor input, agg_target;
  train::JointTargets jt;
  if (net == "joint") {
    input = models::make_joint_input(v0, v1);
    const Shape one{1, 1, v, v, v};
    jt.part_mask = narrow(v1, 1, 0, 1).clone();  // every occupied voxel supervised: the heaviest case
    jt.pivot_mask = jt.part_mask;
    jt.type = Tensor::zeros(one);
    jt.axis = concat({Tensor::zeros(one), Tensor::zeros(one), Tensor::ones(one)}, 1);
    jt.distance = Tensor::full(one, 0.5);
  } else {
    input = unsqueeze(models::record_aggregation_input(s0.history, s0.voxels, s1.voxels), 0);
    agg_target = unsqueeze(models::record_labels(s1.history), 0);
  }
  const std::array<double, 7> weights{0.05, 1, 1, 1, 1, 1, 1};
  double seconds[2] = {0, 0}, cpu[2] = {0, 0};
  uint64_t checksum[2] = {0, 0};
  for (int backend = 0; backend < 2; ++backend) {
    if (only == (backend ? "dense" : "sparse")) continue;  // --only: one backend (for profiling)
    cfg.unet.backend = backend ? models::Backend::Sparse : models::Backend::Dense;
    nn::Rng rng(1);
    std::shared_ptr<models::Net> model = models::build_model(cfg, rng);
    nn::AdamW opt(model->named_parameters(), nn::AdamOptions{});
    const Timing t = best_of(reps, [&] {
      opt.zero_grad();
      Tensor loss;
      if (net == "joint")
        loss = train::joint_loss(std::static_pointer_cast<models::JointNet>(model)->forward(input), jt,
                                 train::JointLossConfig{}).total;
      else
        loss = train::aggregation_loss(std::static_pointer_cast<models::AggregationNet>(model)->forward(input),
                                       agg_target, weights);
      loss.backward();
      opt.step();
    });
    seconds[backend] = t.wall;
    cpu[backend] = t.cpu;
    // FNV-1a of the parameters' bytes after the 1 + reps steps: equal across builds = a kernel change kept every bit.
    uint64_t h = 1469598103934665603ull;
    for (const auto& [name, p] : model->named_parameters()) {
      const auto* b = reinterpret_cast<const unsigned char*>(p.data<float>());
      const int64_t bytes = p.numel() * 4;
      for (int64_t i = 0; i < bytes; ++i) h = (h ^ b[i]) * 1099511628211ull;
    }
    checksum[backend] = h;
  }
  std::printf("dense_s=%.4f sparse_s=%.4f cpu_dense_s=%.4f cpu_sparse_s=%.4f occupied=%lld\n", seconds[0], seconds[1],
              cpu[0], cpu[1], static_cast<long long>(s1.voxels.size()));
  std::printf("# checksum dense=%016llx sparse=%016llx\n", static_cast<unsigned long long>(checksum[0]),
              static_cast<unsigned long long>(checksum[1]));
  return 0;
}

int run_coverage(const std::string& data, int64_t res) {
  const auto reader = open_at(data, res);
  int64_t covered[4] = {0, 0, 0, 0}, sites[4] = {0, 0, 0, 0}, target = 0, voxels_seen = 0;
  int64_t part_voxels = 0, part_covered[4] = {0, 0, 0, 0};  // the joint net's supervised voxels
  for (size_t e = 0; e < reader.num_episodes(); ++e) {
    auto prev = reader.read_step(e, 0);
    for (int t = 1; t <= reader.header().num_steps; ++t) {
      auto now = reader.read_step(e, t);
      const Tensor input = unsqueeze(models::record_aggregation_input(prev.history, prev.voxels, now.voxels), 0);
      const Tensor h1 = models::record_labels(now.history);
      const int64_t* lab = h1.data<int64_t>();
      std::vector<int64_t> wanted, part;
      for (int64_t k = 0; k < h1.numel(); ++k) {
        if (lab[k] != 0) wanted.push_back(k);
        if (prev.move.label >= 2 && lab[k] == prev.move.label) part.push_back(k);
      }
      part_voxels += static_cast<int64_t>(part.size());
      target += static_cast<int64_t>(wanted.size());
      voxels_seen += h1.numel();
      for (int64_t r = 0; r < 4; ++r) {
        const auto level = models::active_sites(
            input, {{models::kHistoryChannels, models::kHistoryChannels + models::kVoxelChannels}, 0, r});
        const auto& keys = level->keys();
        sites[r] += level->rows();
        for (int64_t k : wanted) covered[r] += std::binary_search(keys.begin(), keys.end(), k);
        const auto joint_level = models::active_sites(input, {{models::kHistoryChannels,
                                                               models::kHistoryChannels + models::kVoxelChannels},
                                                              -1, r});
        const auto& jk = joint_level->keys();
        for (int64_t k : part) part_covered[r] += std::binary_search(jk.begin(), jk.end(), k);
      }
      prev = std::move(now);
    }
  }
  for (int64_t r = 0; r < 4; ++r)
    std::printf("margin=%lld coverage=%.4f sites_per_voxel=%.4f joint_part_coverage=%.4f\n",
                static_cast<long long>(r), double(covered[r]) / double(std::max<int64_t>(target, 1)),
                double(sites[r]) / double(std::max<int64_t>(voxels_seen, 1)),
                double(part_covered[r]) / double(std::max<int64_t>(part_voxels, 1)));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data, train_net, only, preset = "configs/models/paper.yaml";
  bool conv = false, coverage = false;
  int64_t res = 48, cin = 32, cout = 32, reps = 5;
  int threads = 2;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_sparse: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--conv") conv = true;
    else if (a == "--coverage") coverage = true;
    else if (a == "--train") train_net = value();
    else if (a == "--data") data = value();
    else if (a == "--only") only = value();
    else if (a == "--preset") preset = value();
    else if (a == "--res") res = std::atoll(value().c_str());
    else if (a == "--cin") cin = std::atoll(value().c_str());
    else if (a == "--cout") cout = std::atoll(value().c_str());
    else if (a == "--reps") reps = std::atoll(value().c_str());
    else if (a == "--threads") threads = std::atoi(value().c_str());
    else {
      std::fprintf(stderr, "bench_sparse: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  omp_set_num_threads(threads);
  try {
    if (data.empty()) throw std::runtime_error("bench_sparse: --data <datagen file> is required");
    if (conv) return run_conv(data, res, cin, cout, reps);
    if (coverage) return run_coverage(data, res);
    if (train_net == "joint" || train_net == "aggregation") return run_train(data, train_net, preset, reps, only);
    throw std::runtime_error("bench_sparse: give --conv or --train aggregation|joint");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sfa: error: %s\n", e.what());
    return 1;
  }
}
