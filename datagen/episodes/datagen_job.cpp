#include "datagen/episodes/datagen_job.h"

#include <omp.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "core/h5_file.h"
#include "core/progress.h"
#include "core/text_file.h"
#include "datagen/dataset/writer.h"
#include "datagen/episodes/datagen_config.h"
#include "datagen/episodes/episode.h"
#include "datagen/episodes/object_sources.h"

namespace sfa::datagen {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using core::read_text;
using core::write_text_atomic;

dataset::DatasetHeader make_header(const DatagenConfig& c, const std::string& git) {
  dataset::DatasetHeader h;
  h.resolution = c.grid.resolution;
  h.grid_min = {c.grid.min.x(), c.grid.min.y(), c.grid.min.z()};
  h.grid_extent = c.grid.extent;
  h.num_points = c.observation.num_points;
  h.num_cameras = c.cameras.num_cameras;
  h.num_steps = c.episode.steps;
  h.hold_epsilon = c.episode.hold_epsilon;
  h.config_yaml = datagen_config_to_yaml(c);
  h.git_revision = git;
  return h;
}

}  // namespace

DatagenResult run_datagen(const DatagenJob& job) {
  const DatagenConfig config = load_datagen_config(job.config);
  const std::vector<EpisodeSource> sources = plan_episode_sources(job.objects, job.count, job.seed, job.split);
  if (job.out.empty()) throw std::runtime_error("datagen: --out is required");
  if (fs::exists(job.out) && !job.overwrite)
    throw std::runtime_error(job.out.string() + ": exists (pass --overwrite to replace it)");
  const dataset::DatasetHeader header = make_header(config, job.git_revision);

  fs::path partial = job.out;
  partial += ".partial";
  const fs::path shards = partial / "episodes", cache = partial / "objects";
  std::ostringstream manifest;
  manifest << "objects: " << job.objects << "\ncount: " << sources.size() << "\nseed: " << job.seed
           << "\nsplit: " << (sources.empty() ? "" : sources[0].split) << "\ngit_revision: " << job.git_revision
           << "\nconfig:\n";
  std::istringstream cfg_lines(header.config_yaml);
  for (std::string line; std::getline(cfg_lines, line);) manifest << "  " << line << "\n";
  fs::create_directories(shards);
  const fs::path manifest_path = partial / "job.yaml";
  if (fs::exists(manifest_path)) {
    if (read_text(manifest_path) != manifest.str())
      throw std::runtime_error(partial.string() + ": holds an interrupted run with other parameters (objects, count, "
                               "seed, split or config); delete it or use another --out");
  } else {
    write_text_atomic(manifest_path, manifest.str());
  }

  const auto shard_of = [&](size_t i) { return shards / (dataset::episode_group_name(i) + ".h5"); };
  const auto failed_of = [&](size_t i) { return shards / (dataset::episode_group_name(i) + ".failed"); };
  std::vector<size_t> pending;
  DatagenResult result;
  for (const EpisodeSource& s : sources) {
    if (fs::exists(shard_of(s.index)) || fs::exists(failed_of(s.index))) ++result.resumed;
    else pending.push_back(s.index);
  }

  const int threads = job.threads > 0 ? job.threads : omp_get_max_threads();
  std::atomic<size_t> done{0}, steps{0};
  const auto start = Clock::now();
  core::ProgressLine progress(job.progress);
  const auto print_progress = [&](bool final) {
    if (!final && (!progress.due() || done.load() == pending.size())) return;
    const double el = std::chrono::duration<double>(Clock::now() - start).count();
    const size_t d = done.load();
    const double rate = el > 0 ? steps.load() / el : 0.0;
    const double eta = d ? el / d * (pending.size() - d) : 0.0;
    char line[160];
    std::snprintf(line, sizeof line, "datagen: %zu/%zu objects (%zu resumed)  %.1f steps/s  ETA %s",
                  result.resumed + d, sources.size(), result.resumed, rate, core::format_duration(eta).c_str());
    progress.show(line, final);
  };

#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (size_t k = 0; k < pending.size(); ++k) {
    const EpisodeSource& s = sources[pending[k]];
    const std::string name = dataset::episode_group_name(s.index);
    std::string error;
    dataset::EpisodeRecord ep;
    try {
      const ArticulatedObject obj = materialize_object(s, cache);
      ep = simulate_episode(obj, plan_episode(obj, config.episode, s.episode_seed), config, s.episode_seed);
      ep.split = s.split;
    } catch (const std::exception& e) {
      error = e.what();
    }
    {
      std::lock_guard<std::mutex> lock(core::h5::hdf5_mutex());  // HDF5 is not thread-safe; the progress line too
      try {
        if (error.empty()) {
          fs::path tmp = shard_of(s.index);
          tmp += ".tmp";
          dataset::DatasetWriter w(tmp, header);
          w.add_episode(name, ep);
          w.close();
          fs::rename(tmp, shard_of(s.index));
        }
      } catch (const std::exception& e) {
        error = e.what();
      }
      if (!error.empty()) {
        const std::string what = s.procedural ? s.category + " seed " + std::to_string(s.object_seed) : s.dir.string();
        progress.message("datagen: episode " + std::to_string(s.index) + " (" + what + ") failed, skipped: " + error);
        try {
          write_text_atomic(failed_of(s.index), what + ": " + error + "\n");
        } catch (const std::exception&) {
        }
      } else {
        steps += ep.steps.size();
      }
      ++done;
      print_progress(false);
    }
  }
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  result.steps = steps.load();
  print_progress(true);

  fs::path tmp_out = job.out;
  tmp_out += ".tmp";
  {
    dataset::DatasetWriter writer(tmp_out, header);
    for (const EpisodeSource& s : sources) {
      if (fs::exists(shard_of(s.index))) {
        writer.copy_episode(shard_of(s.index), dataset::episode_group_name(s.index));
        ++result.episodes;
      } else {
        ++result.failed;
      }
    }
    writer.close();
  }
  fs::rename(tmp_out, job.out);
  result.file_bytes = fs::file_size(job.out);
  if (result.failed) {  // keep the failure notes next to the output, the rest of .partial goes
    std::string notes;
    for (const EpisodeSource& s : sources)
      if (fs::exists(failed_of(s.index))) notes += dataset::episode_group_name(s.index) + " " + read_text(failed_of(s.index));
    fs::path log = job.out;
    log += ".failed.txt";
    write_text_atomic(log, notes);
  }
  fs::remove_all(partial);
  return result;
}

}  // namespace sfa::datagen
