// `sfa datagen`: interaction episodes with supervision labels into an HDF5 dataset (docs/dataset.md).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "datagen/cli/commands.h"
#include "datagen/cli/whole_number_range.h"
#include "datagen/episodes/datagen_job.h"

#ifndef SFA_GIT_REV
#define SFA_GIT_REV "unknown"
#endif

namespace sfa {

void add_datagen_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("datagen", "Generate interaction episodes (points, flow, hold, V_t, H_t^gt, joints) "
                                            "into an HDF5 dataset; resumable");
  static datagen::DatagenJob job;
  static std::string config, out;
  cmd->add_option("--config", config, "Datagen config (configs/datagen/cpu-small.yaml or paper.yaml)")->required();
  cmd->add_option("--objects", job.objects,
                  "procedural:train | procedural:unseen | procedural:all, or a folder of PartNet-Mobility-layout objects")
      ->required();
  cmd->add_option("--count", job.count, "Episodes (one object each), 0..1000000; 0 with a folder = every object once")
      ->default_val(0)
      ->check(whole_number_range(0, 1e6));
  cmd->add_option("--out", out, "Output .h5 (an interrupted run resumes from <out>.partial)")->required();
  cmd->add_option("--seed", job.seed, "Global seed; per-object seeds derive from it and the episode index")
      ->default_val(0)
      ->check(whole_number_range(0, 18446744073709551615.0L));
  cmd->add_option("--split", job.split,
                  "train | val | test: tag and disjoint seed range (default: test for procedural:unseen, else train)");
  cmd->add_option("--threads", job.threads, "Worker threads, 0..1024 (default 0: OpenMP's, i.e. all cores)")
      ->default_val(0)
      ->check(whole_number_range(0, 1024));
  cmd->add_flag("--overwrite", job.overwrite, "Replace an existing output file");
  cmd->add_flag("!--no-progress", job.progress, "No progress line on stderr");
  cmd->callback([] {
    job.config = config;
    job.out = out;
    job.git_revision = SFA_GIT_REV;
    const datagen::DatagenResult r = datagen::run_datagen(job);
    std::printf("datagen: wrote %s: %zu episodes (%zu resumed from an earlier run), %zu failed objects, "
                "%.1f steps/s, %.2f MB\n",
                out.c_str(), r.episodes, r.resumed, r.failed, r.seconds > 0 ? r.steps / r.seconds : 0.0,
                r.file_bytes / 1e6);
    if (r.failed) std::printf("datagen: failure messages in %s.failed.txt\n", out.c_str());
  });
}

}  // namespace sfa
