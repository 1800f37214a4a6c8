// GEMM benchmark: sfa::matmul (Eigen inside) vs OpenBLAS cblas_sgemm, square fp32, same threads, same data,
// same process. Prints one BENCH line per size plus how the machine's fp32 peak was derived.
//   build/bench/bench_gemm [--threads 2] [--sizes 256,512,1024,2048]     (run through scripts/bench.sh gemm)
#include <cblas.h>
#include <immintrin.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tensor/autograd.h"
#include "tensor/ops.h"

extern "C" char* openblas_get_corename(void);
extern "C" char* openblas_get_config(void);
extern "C" void openblas_set_num_threads(int);

using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Best-of timing: repeat until ≥ 0.3 s were spent (at least 3 runs), report the fastest run.
template <class F>
double best_time(F f) {
  f();  // warm-up (page faults, thread pool start)
  double best = 1e30, total = 0;
  int runs = 0;
  while (runs < 3 || total < 0.3) {
    const auto t0 = Clock::now();
    f();
    const double t = seconds_since(t0);
    best = std::min(best, t);
    total += t;
    ++runs;
  }
  return best;
}

// Throughput of independent 512-bit FMAs on one thread (12 accumulators hide the FMA latency): what a core
// really sustains, turbo included. Best of 3 runs.
double fma_probe_gflops_one_thread() {
#if defined(__AVX512F__)
  constexpr int kLanes = 16;
  const long iters = 10'000'000;
  double best = 0;
  for (int run = 0; run < 3; ++run) {
    __m512 acc[12];
    for (int i = 0; i < 12; ++i) acc[i] = _mm512_set1_ps(1.0f + i * 1e-3f);
    const __m512 m = _mm512_set1_ps(0.999999f), a = _mm512_set1_ps(1e-7f);
    const auto t0 = Clock::now();
    for (long it = 0; it < iters; ++it)
      for (int i = 0; i < 12; ++i) acc[i] = _mm512_fmadd_ps(acc[i], m, a);
    const double t = seconds_since(t0);
    __m512 s = acc[0];
    for (int i = 1; i < 12; ++i) s = _mm512_add_ps(s, acc[i]);
    volatile float sink = _mm512_reduce_add_ps(s);
    (void)sink;
    best = std::max(best, 2.0 * kLanes * 12 * iters / t / 1e9);
  }
  return best;
#else
  return 0;
#endif
}

double max_clock_ghz() {
  std::ifstream f("/sys/devices/system/cpu/cpu0/cpufreq/cpuinfo_max_freq");
  double khz = 0;
  if (f >> khz && khz > 0) return khz / 1e6;
  std::ifstream c("/proc/cpuinfo");
  std::string line;
  while (std::getline(c, line))
    if (line.rfind("cpu MHz", 0) == 0) return std::stod(line.substr(line.find(':') + 1)) / 1e3;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int threads = 2;
  std::vector<int> sizes{256, 512, 1024, 2048};
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--sizes") && i + 1 < argc) {
      sizes.clear();
      std::stringstream ss(argv[++i]);
      std::string tok;
      while (std::getline(ss, tok, ',')) sizes.push_back(std::stoi(tok));
    } else {
      std::fprintf(stderr, "usage: bench_gemm [--threads N] [--sizes 256,512,...]\n");
      return 2;
    }
  }
  omp_set_num_threads(threads);
  openblas_set_num_threads(threads);

  // Peak = threads × one core's fp32 FMA throughput = threads × clock × 16 lanes (AVX-512) × 2 flop/FMA × FMA
  // units. The clock under turbo is not readable in a VM, so one core's FMA rate is measured and the clock it
  // implies (with 2 FMA units, as on Zen 4/5 and Xeon Gold/Platinum) is printed beside the nominal one.
  const int lanes = 16, fma_units = 2;
  const double core = fma_probe_gflops_one_thread();
  const double peak = core * threads;
  std::printf("# openblas core=%s config=%s\n", openblas_get_corename(), openblas_get_config());
  std::printf("# peak_gflops = %d threads x %.1f GFLOP/s per core (measured FMA probe) = %.1f; implies %.2f GHz x %d "
              "fp32 lanes x 2 flop/FMA x %d FMA units (nominal clock %.2f GHz)\n",
              threads, core, peak, core / (lanes * 2 * fma_units), lanes, fma_units, max_clock_ghz());

  for (int n : sizes) {
    std::vector<float> va(size_t(n) * n), vb(size_t(n) * n);
    for (size_t i = 0; i < va.size(); ++i) va[i] = std::sin(0.001f * i), vb[i] = std::cos(0.002f * i);
    const sfa::Tensor a = sfa::Tensor::from_vector(va, {n, n}), b = sfa::Tensor::from_vector(vb, {n, n});
    std::vector<float> c(size_t(n) * n);
    sfa::Tensor out;
    sfa::NoGrad ng;
    const double sfa_s = best_time([&] { out = sfa::matmul(a, b); });
    const double ref_s = best_time([&] {
      cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, n, n, n, 1.0f, va.data(), n, vb.data(), n, 0.0f,
                  c.data(), n);
    });
    // Same result (relative to the output scale) — a benchmark of a wrong kernel is worthless.
    double err = 0, scale = 0;
    const float* po = out.data<float>();
    for (size_t i = 0; i < c.size(); ++i) err = std::max(err, (double)std::abs(po[i] - c[i])), scale = std::max(scale, (double)std::abs(c[i]));
    const double gflops = 2.0 * n * n * n / sfa_s / 1e9;
    std::printf("BENCH gemm-%d sfa_s=%.6f ref_s=%.6f speedup=%.3f sfa_gflops=%.1f peak_gflops=%.1f ref_gflops=%.1f "
                "max_rel_diff=%.1e\n",
                n, sfa_s, ref_s, ref_s / sfa_s, gflops, peak, 2.0 * n * n * n / ref_s / 1e9, err / scale);
    std::fflush(stdout);
  }
  return 0;
}
