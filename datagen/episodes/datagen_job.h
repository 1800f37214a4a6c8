// A whole `sfa datagen` run: episodes in parallel over objects, one shard file per finished episode, merged into
// the output at the end. Crash safety and resume (docs/dataset.md, "Crash safety"):
//   <out>.partial/job.yaml          the run's parameters; a resume with different ones is refused
//   <out>.partial/episodes/NNNNNN.h5      one finished episode (written as .tmp, then renamed: atomic)
//   <out>.partial/episodes/NNNNNN.failed  an object that failed, with the message (not retried)
//   <out>.partial/objects/          procedural objects generated for the run
// Running the same command again skips the finished episodes; the merge copies shards in episode order into
// <out>.tmp and renames it to <out>, so the result does not depend on interruptions or thread count.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

namespace sfa::datagen {

struct DatagenJob {
  std::filesystem::path config;
  std::string objects;      // procedural:train|unseen|all or a folder
  size_t count = 0;         // episodes (0: one per object of a folder)
  std::filesystem::path out;
  uint64_t seed = 0;
  std::string split;        // "" = default for the objects spec
  int threads = 0;          // 0: OpenMP default
  bool overwrite = false;   // replace an existing <out>
  bool progress = true;     // progress line on stderr
  std::string git_revision = "unknown";
};

struct DatagenResult {
  size_t episodes = 0;       // in the output file
  size_t failed = 0;         // objects skipped with an error
  size_t resumed = 0;        // episodes found finished from an earlier run
  size_t steps = 0;          // step records (T + 1 per episode) computed by this run
  double seconds = 0;        // wall time of this run's episode generation
  uintmax_t file_bytes = 0;
};

// Throws std::runtime_error on a bad config/objects spec, an existing output without `overwrite`, or a partial
// run made with other parameters. Failures of single objects are reported on stderr and counted, not thrown.
DatagenResult run_datagen(const DatagenJob& job);

}  // namespace sfa::datagen
