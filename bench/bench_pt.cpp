// Point Transformer benchmark (run through `scripts/bench.sh pt`, which compares with bench/torch_pt.py):
//   build/bench/bench_pt [--channels 32] [--points 2048] [--neighbours 16] [--reps 10] [--threads 2]
//       one PointTransformerBlock forward+backward (float32, train mode, one cloud, loss sum(out * R), kNN inside);
//       prints `sfa_s=<median wall seconds> cpu_s=<median process CPU seconds> peak_rss_mb=<peak resident MB>`
//       and the time of each part.
//   build/bench/bench_pt --knn [--points 2048] [--neighbours 16]
//       kNN of a cloud against itself: sfa's blocked brute force vs PCL's KdTreeFLANN (build + queries), and
//       whether both return the same neighbours.
#include <omp.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "nn/init.h"
#include "nn/kernels/point_knn.h"
#include "nn/point_transformer.h"
#include "tensor/autograd.h"
#include "tensor/ops.h"

using Clock = std::chrono::steady_clock;
using namespace sfa;

namespace {

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// CPU seconds of the whole process (all threads, user + system): on a loaded machine wall time also counts the
// time other processes held the cores, CPU time does not.
double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

Tensor uniform_tensor(const Shape& shape, double lo, double hi, nn::Rng& rng) {
  Tensor t = Tensor::empty(shape);
  nn::uniform_(t, lo, hi, rng);
  return t;
}

int bench_knn(int64_t n, int k, int reps) {
  nn::Rng rng(1);
  const Tensor p = uniform_tensor({n, 3}, -1, 1, rng);
  const float* xyz = p.data<float>();
  std::vector<int64_t> idx(n * k);
  std::vector<float> dist(n * k);
  std::vector<double> t_brute, t_pcl;
  for (int r = 0; r < reps + 1; ++r) {
    auto t0 = Clock::now();
    nn::kernels::knn_query(xyz, n, xyz, n, k, idx.data(), dist.data());
    if (r) t_brute.push_back(seconds_since(t0));
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (int64_t i = 0; i < n; ++i) cloud->push_back(pcl::PointXYZ(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]));
  std::vector<std::vector<int>> pcl_idx(n, std::vector<int>(k));
  for (int r = 0; r < reps + 1; ++r) {
    auto t0 = Clock::now();
    pcl::KdTreeFLANN<pcl::PointXYZ> tree;
    tree.setInputCloud(cloud);
#pragma omp parallel
    {
      std::vector<float> d2(k);
#pragma omp for schedule(static)
      for (int64_t i = 0; i < n; ++i) tree.nearestKSearch((*cloud)[i], k, pcl_idx[i], d2);
    }
    if (r) t_pcl.push_back(seconds_since(t0));
  }
  int64_t differ = 0;
  for (int64_t i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) differ += pcl_idx[i][j] != idx[i * k + j];
  std::printf("knn n=%lld k=%d threads=%d brute_force_s=%.6f pcl_kdtree_s=%.6f pcl/brute=%.2f differing_indices=%lld\n",
              (long long)n, k, omp_get_max_threads(), median(t_brute), median(t_pcl),
              median(t_pcl) / median(t_brute), (long long)differ);
  return 0;
}

int bench_block(int64_t C, int64_t n, int64_t k, int reps) {
  nn::Rng rng(0);
  nn::PointTransformerBlock block(C, 8, k, rng);
  const Tensor p = uniform_tensor({n, 3}, -1, 1, rng);
  Tensor x = uniform_tensor({n, C}, -1, 1, rng).set_requires_grad(true);
  const Tensor R = uniform_tensor({n, C}, -1, 1, rng);
  const nn::Offsets o{n};
  std::vector<double> total, cpu, t_knn, t_fwd, t_bwd;
  for (int r = 0; r < reps + 2; ++r) {  // two warm-up runs
    block.zero_grad();
    x.zero_grad();
    const auto t0 = Clock::now();
    const double c0 = process_cpu_seconds();
    const nn::Neighbourhood nb = block.transformer2->neighbours(p, o);
    const double a = seconds_since(t0);
    const Tensor loss = sum(mul(block.forward(p, x, nb), R));
    const double b = seconds_since(t0);
    loss.backward();
    const double c = seconds_since(t0);
    if (r >= 2) {
      total.push_back(c);
      cpu.push_back(process_cpu_seconds() - c0);
      t_knn.push_back(a);
      t_fwd.push_back(b - a);
      t_bwd.push_back(c - b);
    }
  }
  std::printf("# sfa block C=%lld n=%lld k=%lld threads=%d: knn %.4f s, forward %.4f s, backward %.4f s (medians)\n",
              (long long)C, (long long)n, (long long)k, omp_get_max_threads(), median(t_knn), median(t_fwd),
              median(t_bwd));
  std::printf("sfa_s=%.6f cpu_s=%.6f peak_rss_mb=%.1f\n", median(total), median(cpu), peak_rss_mb());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int64_t channels = 32, points = 2048, neighbours = 16;
  int reps = 10, threads = 0;
  bool knn = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> long long {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_pt: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return std::atoll(argv[++i]);
    };
    if (a == "--channels") channels = value();
    else if (a == "--points") points = value();
    else if (a == "--neighbours") neighbours = value();
    else if (a == "--reps") reps = int(value());
    else if (a == "--threads") threads = int(value());
    else if (a == "--knn") knn = true;
    else {
      std::fprintf(stderr, "bench_pt: unknown argument '%s'\n", a.c_str());
      return 2;
    }
  }
  if (threads > 0) omp_set_num_threads(threads);
  if (channels < 8 || channels % 8 || points < neighbours || neighbours < 1 || reps < 1) {
    std::fprintf(stderr, "bench_pt: need channels a multiple of 8, points >= neighbours >= 1, reps >= 1\n");
    return 2;
  }
  return knn ? bench_knn(points, int(neighbours), reps) : bench_block(channels, points, neighbours, reps);
}
