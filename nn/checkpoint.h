// HDF5 checkpoints of a Module (parameters and buffers), optionally with optimizer state and the training step.
//
// File layout (format_version 1; readable with h5py):
//   /                      attributes: format = "sfa-checkpoint" (string), format_version = 1 (int64),
//                          config (string: the model config, e.g. YAML, stored verbatim), train_step (int64, -1 = none)
//   /model/<name>          one dataset per parameter and buffer, named by its flat hierarchical name
//                          ("enc.1.attn.q.weight": '.' is an ordinary character in HDF5 link names, no subgroups);
//                          float32 / float64 / int64 little-endian, the tensor's shape (a 0-d tensor is a scalar);
//                          non-empty arrays are one chunk with a Fletcher-32 checksum (corruption = read error).
//   /optimizer             only when saved with an optimizer; attributes kind ("sgd" | "adam" | "adamw") and lr
//                          (float64); datasets "<param name>.step" (int64 [1]), "<param name>.exp_avg", ...
//                          (Optimizer::state()).
// Files are written in the HDF5 1.10 format, whose metadata (attributes, object headers, chunk indexes) is
// checksummed, so damage anywhere is a read error (older 1.8-format checkpoints still load). A tensor whose
// declared shape holds more bytes than the file is refused before allocating (tensors are stored uncompressed).
// Writes go to "<path>.tmp-<pid>" and are renamed over `path` only when complete, so a crash never leaves a
// partial file under the real name. HDF5's own error printing is switched off; every HDF5 failure becomes a
// std::runtime_error that names the file.
#pragma once
#include <cstdint>
#include <string>

#include "nn/module.h"
#include "nn/optim.h"

namespace sfa::nn {

constexpr int64_t kCheckpointFormatVersion = 1;

struct CheckpointMeta {
  std::string config;       // model config text
  int64_t train_step = -1;  // -1 = not recorded
  bool has_optimizer = false;  // filled in by the readers
};

void save_checkpoint(const std::string& path, const Module& model, const CheckpointMeta& meta,
                     const Optimizer* optimizer = nullptr);

// Validates the file (HDF5, format, version) and returns its attributes, without reading tensors.
CheckpointMeta read_checkpoint_meta(const std::string& path);

// Loads every parameter and buffer into `model` (copying into the existing tensors' storage). Every name and
// shape (and dtype) is checked first; all mismatches — missing, unexpected, shape differs — are reported by name
// in one std::invalid_argument, and then the model is left untouched. With `optimizer`, its state and lr are
// loaded too (an error when the file has none or its kind differs).
CheckpointMeta load_checkpoint(const std::string& path, Module& model, Optimizer* optimizer = nullptr);

}  // namespace sfa::nn
