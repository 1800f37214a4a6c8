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


// The job's .partial folder: one shard per finished episode, a .failed note per failed one, the object cache.
struct PartialRun {
  fs::path dir, shards, cache;
  fs::path shard(size_t i) const { return shards / (dataset::episode_group_name(i) + ".h5"); }
  fs::path failed(size_t i) const { return shards / (dataset::episode_group_name(i) + ".failed"); }
};

PartialRun partial_run(const fs::path& out) {
  PartialRun p;
  p.dir = out;
  p.dir += ".partial";
  p.shards = p.dir / "episodes";
  p.cache = p.dir / "objects";
  return p;
}

// The parameters a resumed run must share with the interrupted one.
std::string job_manifest(const DatagenJob& job, const std::vector<EpisodeSource>& sources,
                         const dataset::DatasetHeader& header) {
  std::ostringstream manifest;
  manifest << "objects: " << job.objects << "\ncount: " << sources.size() << "\nseed: " << job.seed
           << "\nsplit: " << (sources.empty() ? "" : sources[0].split) << "\ngit_revision: " << job.git_revision
           << "\nconfig:\n";
  std::istringstream cfg_lines(header.config_yaml);
  for (std::string line; std::getline(cfg_lines, line);) manifest << "  " << line << "\n";
  return manifest.str();
}

// Creates the .partial folder, or checks that the one there was started with the same manifest.
void open_partial_run(const PartialRun& partial, const std::string& manifest) {
  fs::create_directories(partial.shards);
  const fs::path manifest_path = partial.dir / "job.yaml";
  if (fs::exists(manifest_path)) {
    if (read_text(manifest_path) != manifest)
      throw std::runtime_error(partial.dir.string() + ": holds an interrupted run with other parameters (objects, "
                               "count, seed, split or config); delete it or use another --out");
  } else {
    write_text_atomic(manifest_path, manifest);
  }
}

// One episode of a source; its object built or loaded into the cache.
dataset::EpisodeRecord simulate_source(const EpisodeSource& s, const fs::path& cache, const DatagenConfig& config) {
  const ArticulatedObject obj = materialize_object(s, cache);
  dataset::EpisodeRecord ep =
      simulate_episode(obj, plan_episode(obj, config.episode, s.episode_seed), config, s.episode_seed);
  ep.split = s.split;
  return ep;
}

// The episode's shard, atomically (temp + rename). The caller holds the HDF5 lock.
void write_shard(const PartialRun& partial, const EpisodeSource& s, const dataset::DatasetHeader& header,
                 const dataset::EpisodeRecord& ep) {
  fs::path tmp = partial.shard(s.index);
  tmp += ".tmp";
  dataset::DatasetWriter w(tmp, header);
  w.add_episode(dataset::episode_group_name(s.index), ep);
  w.close();
  fs::rename(tmp, partial.shard(s.index));
}

// Generates the pending episodes in parallel, one shard each; a failed episode is reported, noted and skipped.
void generate_episodes(const DatagenJob& job, const DatagenConfig& config, const std::vector<EpisodeSource>& sources,
                       const std::vector<size_t>& pending, const PartialRun& partial,
                       const dataset::DatasetHeader& header, DatagenResult& result) {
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
    std::string error;
    dataset::EpisodeRecord ep;
    try {
      ep = simulate_source(s, partial.cache, config);
    } catch (const std::exception& e) {
      error = e.what();
    }
    {
      std::lock_guard<std::mutex> lock(core::h5::hdf5_mutex());  // HDF5 is not thread-safe; the progress line too
      try {
        if (error.empty()) write_shard(partial, s, header, ep);
      } catch (const std::exception& e) {
        error = e.what();
      }
      if (!error.empty()) {
        const std::string what = s.procedural ? s.category + " seed " + std::to_string(s.object_seed) : s.dir.string();
        progress.message("datagen: episode " + std::to_string(s.index) + " (" + what + ") failed, skipped: " + error);
        try {
          write_text_atomic(partial.failed(s.index), what + ": " + error + "\n");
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
}

// Every shard, in source order, into job.out (temp + rename); failure notes beside it; .partial removed.
void merge_shards(const DatagenJob& job, const std::vector<EpisodeSource>& sources, const PartialRun& partial,
                  const dataset::DatasetHeader& header, DatagenResult& result) {
  fs::path tmp_out = job.out;
  tmp_out += ".tmp";
  {
    dataset::DatasetWriter writer(tmp_out, header);
    for (const EpisodeSource& s : sources) {
      if (fs::exists(partial.shard(s.index))) {
        writer.copy_episode(partial.shard(s.index), dataset::episode_group_name(s.index));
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
      if (fs::exists(partial.failed(s.index)))
        notes += dataset::episode_group_name(s.index) + " " + read_text(partial.failed(s.index));
    fs::path log = job.out;
    log += ".failed.txt";
    write_text_atomic(log, notes);
  }
  fs::remove_all(partial.dir);
}

}  // namespace

DatagenResult run_datagen(const DatagenJob& job) {
  const DatagenConfig config = load_datagen_config(job.config);
  const std::vector<EpisodeSource> sources = plan_episode_sources(job.objects, job.count, job.seed, job.split);
  if (job.out.empty()) throw std::runtime_error("datagen: --out is required");
  if (fs::exists(job.out) && !job.overwrite)
    throw std::runtime_error(job.out.string() + ": exists (pass --overwrite to replace it)");
  const dataset::DatasetHeader header = make_header(config, job.git_revision);
  const PartialRun partial = partial_run(job.out);
  open_partial_run(partial, job_manifest(job, sources, header));

  DatagenResult result;
  std::vector<size_t> pending;  // episodes an interrupted run has not finished
  for (const EpisodeSource& s : sources) {
    if (fs::exists(partial.shard(s.index)) || fs::exists(partial.failed(s.index))) ++result.resumed;
    else pending.push_back(s.index);
  }
  generate_episodes(job, config, sources, pending, partial, header, result);
  merge_shards(job, sources, partial, header, result);
  return result;
}

}  // namespace sfa::datagen
