// Conv3d 3x3x3 (stride 1, padding 1, bias) forward + backward (grad input, grad weight, grad bias), batch 1, timed
// two ways: as PyTorch is (bench/torch_conv3d.py), through autograd — nn::conv3d on fresh tensors every repetition,
// y.backward(gy) — and on the raw kernels (nn/kernels/conv3d.h) with preallocated buffers. Prints one line
// "sfa_s=<best wall seconds of one autograd fwd+bwd> cpu_s=<its process CPU seconds> sfa_gflops=<at sfa_s>
// kernel_s=<best wall seconds of the kernels alone> kernel_cpu_s=.. peak_rss_mb=.. checksum=.. forward_s=..
// grad_input_s=.. grad_weight_s=.." (the last three: best kernel time of each part alone);
// scripts/bench.sh pairs it with bench/torch_conv3d.py (same shapes, same threads) into a BENCH line. FLOPs counted:
// 3 x 2 x Cout x Cin x 27 x voxels (forward, grad input, grad weight; the bias sums are not counted), the count of a
// direct convolution: the Winograd forward and grad input do 2.25x fewer, so sfa_gflops can exceed the peak.
//   bench_conv3d --res 96 --cin 32 --cout 32 [--reps 3]
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "nn/conv.h"
#include "nn/kernels/conv3d.h"
#include "tensor/autograd.h"

namespace k = sfa::nn::kernels;

int main(int argc, char** argv) {
  int64_t res = 48, cin = 21, cout = 16, reps = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    const int64_t v = std::atoll(argv[i + 1]);
    if (a == "--res") res = v;
    else if (a == "--cin") cin = v;
    else if (a == "--cout") cout = v;
    else if (a == "--reps") reps = v;
    else {
      std::fprintf(stderr, "bench_conv3d: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  const auto g = k::Conv3dGeometry::make("bench_conv3d", 1, cin, cout, res, res, res, 3, 1, 1);
  std::mt19937 rng(0);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  auto filled = [&](size_t n) {
    std::vector<float> v(n);
    for (auto& e : v) e = u(rng);
    return v;
  };
  const auto x = filled(cin * g.in_spatial()), w = filled(g.weight_numel()), b = filled(cout);
  const auto gy = filled(cout * g.out_spatial());
  std::vector<float> y(cout * g.out_spatial()), gx(x.size()), gw(w.size()), gb(cout);
  auto cpu_now = [] {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
  };
  double best = 1e30, best_cpu = 1e30, phase[3] = {1e30, 1e30, 1e30};
  using clock = std::chrono::steady_clock;
  auto secs = [](clock::time_point a, clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  for (int64_t r = 0; r < reps + 1; ++r) {  // first run warms caches and page-faults the buffers
    const double c0 = cpu_now();
    const auto t0 = clock::now();
    k::conv3d_forward(g, x.data(), w.data(), b.data(), y.data());
    const auto t1 = clock::now();
    k::conv3d_backward_input(g, gy.data(), w.data(), gx.data());
    const auto t2 = clock::now();
    k::conv3d_backward_weight(g, x.data(), gy.data(), gw.data(), gb.data());
    const auto t3 = clock::now();
    const double cs = cpu_now() - c0;
    if (r > 0) {
      best = std::min(best, secs(t0, t3)), best_cpu = std::min(best_cpu, cs);
      phase[0] = std::min(phase[0], secs(t0, t1)), phase[1] = std::min(phase[1], secs(t1, t2));
      phase[2] = std::min(phase[2], secs(t2, t3));
    }
  }
  // Through autograd, as a training step runs it: fresh tensors (allocation, zeroing of the gradients included).
  double best_ag = 1e30, best_ag_cpu = 1e30;
  for (int64_t r = 0; r < reps + 1; ++r) {
    const double c0 = cpu_now();
    const auto t0 = clock::now();
    sfa::Tensor xt = sfa::Tensor::from_vector(x, {1, cin, res, res, res}).set_requires_grad(true);
    sfa::Tensor wt = sfa::Tensor::from_vector(w, {cout, cin, 3, 3, 3}).set_requires_grad(true);
    sfa::Tensor bt = sfa::Tensor::from_vector(b, {cout}).set_requires_grad(true);
    sfa::Tensor yt = sfa::nn::conv3d(xt, wt, bt, 1, 1);
    yt.backward(sfa::Tensor::from_vector(gy, {1, cout, res, res, res}));
    const double cs = cpu_now() - c0;
    if (r > 0) best_ag = std::min(best_ag, secs(t0, clock::now())), best_ag_cpu = std::min(best_ag_cpu, cs);
  }
  const double flops = 3.0 * 2.0 * cout * cin * 27.0 * g.out_spatial();
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("sfa_s=%.4f cpu_s=%.4f sfa_gflops=%.1f kernel_s=%.4f kernel_cpu_s=%.4f peak_rss_mb=%.0f checksum=%.6g "
              "forward_s=%.4f grad_input_s=%.4f grad_weight_s=%.4f\n",
              best_ag, best_ag_cpu, flops / best_ag * 1e-9, best, best_cpu, ru.ru_maxrss / 1024.0,
              static_cast<double>(y[123] + gx[456] + gw[7] + gb[0]), phase[0], phase[1], phase[2]);
  return 0;
}
