// Training-step benchmark (run through `scripts/bench.sh train`, which compares with bench/torch_train.py):
//   build/bench/bench_train --net hold|push|aggregation|joint --preset configs/models/cpu-small.yaml
//                           [--batch B] [--points 2048] [--reps 5] [--threads 2]
// One training step = forward + loss (the trainer's: train/losses.h) + backward + AdamW step, on a synthetic batch
// of the net's real input shape (B clouds of n points, or B volumes of v^3 with ~3 % occupied voxels). Prints
// `sfa_samples_per_s=<B / median wall s> cpu_samples_per_s=<B / median process CPU s> peak_rss_mb=<MB>`.
#include <omp.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "bench/bench_clock.h"
#include "models/model_io.h"
#include "models/point_input.h"
#include "nn/optim.h"
#include "tensor/ops.h"
#include "train/losses.h"

using namespace sfa;
using Clock = std::chrono::steady_clock;
using bench::peak_rss_mb;
using bench::process_cpu_seconds;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

Tensor uniform(const Shape& s, nn::Rng& rng, double lo, double hi) {
  Tensor t = Tensor::empty(s);
  nn::uniform_(t, lo, hi, rng);
  return t;
}

models::PointInput cloud(int64_t n, bool push, nn::Rng& rng) {
  Tensor pts = uniform({n, 9}, rng, -1, 1);
  std::vector<float> h(n * 7, 0.0f);
  for (int64_t i = 0; i < n; ++i) h[i * 7 + 1 + rng.randint(2)] = 1;
  const Tensor hist = Tensor::from_vector(h, {n, 7});
  return push ? models::make_push_input(pts, hist, {0.1f, 0.2f, 0.3f}) : models::make_hold_input(pts, hist);
}

Tensor volumes(int64_t B, int64_t C, int64_t v, nn::Rng& rng) {
  Tensor t = Tensor::zeros({B, C, v, v, v});
  float* d = t.data<float>();
  const int64_t vol = v * v * v;
  for (int64_t b = 0; b < B; ++b)
    for (int64_t x = 0; x < vol; ++x)
      if (rng.uniform() < 0.03)
        for (int64_t c = 0; c < C; ++c) d[(b * C + c) * vol + x] = static_cast<float>(rng.uniform());
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  std::string net = "hold", preset_path = "configs/models/cpu-small.yaml";
  int64_t batch = 0, points = 2048, reps = 5;
  int threads = 2;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--net") net = argv[i + 1];
    else if (a == "--preset") preset_path = argv[i + 1];
    else if (a == "--batch") batch = std::atoll(argv[i + 1]);
    else if (a == "--points") points = std::atoll(argv[i + 1]);
    else if (a == "--reps") reps = std::atoll(argv[i + 1]);
    else if (a == "--threads") threads = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "bench_train: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  omp_set_num_threads(threads);
  const models::ModelPreset preset = models::load_model_preset(preset_path);
  const bool point_net = net == "hold" || net == "push";
  if (batch <= 0) batch = point_net ? 4 : 2;
  models::ModelConfig cfg = net == "hold"          ? preset.hold
                            : net == "push"        ? preset.push
                            : net == "aggregation" ? preset.aggregation
                                                   : preset.joint;
  // The PyTorch reference has the paper's flow head ([N, 3], plain MSE): benchmark the same head, whatever the
  // preset ships (cpu-small's score_flow adds one output channel and a BCE).
  if (net == "push") cfg.push_head = models::PushHead::Flow;
  // Likewise the volume nets: the reference is the dense U-Net on random dense volumes, so the dense backend here
  // (the sparse one on every site of a dense input is its worst case; `bench.sh sparse` times it on real volumes).
  cfg.unet.backend = models::Backend::Dense;
  nn::Rng rng(1);
  std::shared_ptr<models::Net> model = models::build_model(cfg, rng);
  nn::AdamW opt(model->named_parameters(), nn::AdamOptions{});
  const int64_t v = cfg.grid.resolution;

  // Inputs and targets, built once.
  models::PointBatch pb;
  Tensor vin, hold_t, flow_t, agg_t;
  train::JointTargets jt;
  if (point_net) {
    std::vector<models::PointInput> clouds;
    for (int64_t b = 0; b < batch; ++b) clouds.push_back(cloud(points, net == "push", rng));
    pb = models::batch_points(clouds);
    std::vector<float> h(batch * points);
    for (float& x : h) x = rng.uniform() < 0.6 ? 1.0f : 0.0f;
    hold_t = Tensor::from_vector(h, {batch * points});
    flow_t = uniform({batch * points, 3}, rng, -0.1, 0.1);
  } else if (net == "aggregation") {
    vin = volumes(batch, models::kAggregationInputChannels, v, rng);
    std::vector<int64_t> t(batch * v * v * v);
    for (int64_t& x : t) x = rng.uniform() < 0.97 ? 0 : 1 + rng.randint(3);
    agg_t = Tensor::from_vector(t, {batch, v, v, v});
  } else {
    vin = volumes(batch, models::kJointInputChannels, v, rng);
    const Shape one{batch, 1, v, v, v};
    jt.part_mask = Tensor::zeros(one);
    float* m = jt.part_mask.data<float>();
    for (int64_t x = 0; x < jt.part_mask.numel(); ++x) m[x] = rng.uniform() < 0.01 ? 1.0f : 0.0f;
    jt.pivot_mask = jt.part_mask;
    jt.type = Tensor::zeros(one);
    jt.axis = concat({Tensor::zeros(one), Tensor::zeros(one), Tensor::ones(one)}, 1);
    jt.distance = uniform(one, rng, 0, 1);
  }
  const std::array<double, 7> weights{0.05, 1, 1, 1, 1, 1, 1};

  auto step = [&] {
    opt.zero_grad();
    Tensor loss;
    if (net == "hold") {
      loss = train::hold_loss(std::static_pointer_cast<models::HoldNet>(model)->forward(pb), hold_t, 1.0);
    } else if (net == "push") {
      // The paper's plain MSE (moving weight 1), as the PyTorch reference.
      loss = train::push_loss(std::static_pointer_cast<models::PushNet>(model)->forward(pb), flow_t,
                              Tensor::ones({flow_t.size(0), 1}), 1.0);
    } else if (net == "aggregation") {
      loss = train::aggregation_loss(std::static_pointer_cast<models::AggregationNet>(model)->forward(vin), agg_t,
                                     weights);
    } else {
      loss = train::joint_loss(std::static_pointer_cast<models::JointNet>(model)->forward(vin), jt,
                               train::JointLossConfig{})
                 .total;
    }
    loss.backward();
    opt.step();
  };
  step();  // warm-up
  std::vector<double> wall, cpu;
  for (int64_t r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    const double c0 = process_cpu_seconds();
    step();
    wall.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    cpu.push_back(process_cpu_seconds() - c0);
  }
  std::printf("sfa_samples_per_s=%.4f cpu_samples_per_s=%.4f peak_rss_mb=%.1f\n", batch / median(wall),
              batch / median(cpu), peak_rss_mb());
  return 0;
}
