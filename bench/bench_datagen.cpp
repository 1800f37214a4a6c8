// Datagen throughput and size: whole `sfa datagen` runs (procedural:train objects, generation + episodes + HDF5
// shards + merge) with each preset. Prints per preset
//   BENCH datagen preset=<name> steps_per_s=<step records per second> mb_per_episode=<MB> episodes=<..>
//         threads=<..> seconds=<..> ms_per_step_per_thread=<..> cpu_steps_per_s=<steps per process-CPU second>
// (the CPU figure, merge included, is the steadier one when other processes share the cores)
// A step record is one observation with its targets (T + 1 = 6 per episode).
//   bench_datagen [--configs DIR] [--count-small 24] [--count-paper 6] [--threads 2]
#include <omp.h>
#include <unistd.h>

#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

#include "datagen/episodes/datagen_job.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) try {
  std::string configs = "configs/datagen";
  int count_small = 24, count_paper = 6, threads = omp_get_max_threads();
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--configs") configs = argv[i + 1];
    else if (a == "--count-small") count_small = std::atoi(argv[i + 1]);
    else if (a == "--count-paper") count_paper = std::atoi(argv[i + 1]);
    else if (a == "--threads") threads = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "bench_datagen: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  const fs::path dir = fs::temp_directory_path() / ("sfa_bench_datagen_" + std::to_string(getpid()));
  fs::create_directories(dir);
  for (const auto& [preset, count] : {std::pair<std::string, int>{"cpu-small", count_small}, {"paper", count_paper}}) {
    sfa::datagen::DatagenJob job;
    job.config = fs::path(configs) / (preset + ".yaml");
    job.objects = "procedural:train";
    job.count = static_cast<size_t>(count);
    job.out = dir / (preset + ".h5");
    job.seed = 1;
    job.threads = threads;
    job.progress = false;
    const std::clock_t cpu0 = std::clock();
    const sfa::datagen::DatagenResult r = sfa::datagen::run_datagen(job);
    const double cpu_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;  // incl. merge
    const double steps_per_s = r.seconds > 0 ? r.steps / r.seconds : 0.0;
    std::printf("BENCH datagen preset=%s steps_per_s=%.2f mb_per_episode=%.3f episodes=%zu failed=%zu threads=%d "
                "seconds=%.1f ms_per_step_per_thread=%.1f cpu_steps_per_s=%.2f\n",
                preset.c_str(), steps_per_s, r.episodes ? r.file_bytes / 1e6 / r.episodes : 0.0, r.episodes, r.failed,
                threads, r.seconds, steps_per_s > 0 ? 1000.0 * threads / steps_per_s : 0.0, cpu_s > 0 ? r.steps / cpu_s : 0.0);
    std::fflush(stdout);
  }
  fs::remove_all(dir);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_datagen: error: %s\n", e.what());
  return 1;
}
