// Model configs of the SfA networks (SPEC §4): which net, the voxel grid it works on, and its backbone widths.
//
// Two YAML forms (models/README.md documents both, configs/models/*.yaml are the presets):
//  * a preset file: top-level `grid` plus one section per net (`hold`, `push`, `aggregation`, `joint`), each
//    holding its backbone (`point_transformer` for hold/push, `unet` for aggregation/joint);
//  * one net's config (what a checkpoint stores in its `config` attribute): `net: <kind>`, `grid`, backbone.
// Parsing is strict: an unknown key, a wrong type or an inconsistent value throws std::runtime_error
// "<source>: key '<dotted.key>' (line N): <what is wrong>", before any model is built.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/voxel_grid.h"

namespace sfa::models {

inline constexpr int64_t kPointChannels = 9;    // P_t per point: xyz, normal, rgb
inline constexpr int64_t kVoxelChannels = 7;    // V_t per voxel: occupancy, mean normal, mean rgb
inline constexpr int64_t kHistoryChannels = 7;  // d: 0 free space, 1 base + undiscovered, 2..6 discovered parts
inline constexpr int64_t kHoldInputChannels = kPointChannels + kHistoryChannels;  // 16 (counts xyz)
inline constexpr int64_t kPushInputChannels = kHoldInputChannels + 1;             // 17: + distance to the hold point
inline constexpr int64_t kAggregationInputChannels = kHistoryChannels + 2 * kVoxelChannels;  // 21
inline constexpr int64_t kJointInputChannels = 2 * kVoxelChannels;                         // 14
inline constexpr int64_t kJointOutputChannels = 5;  // type logit, axis (3), revolute pivot distance

enum class NetKind { Hold, Push, Aggregation, Joint };
const char* net_kind_name(NetKind kind);  // "hold", "push", "aggregation", "joint"

// The voxel grid of a net's input (SPEC §2): the one convention of core/voxel_grid.h.
using core::VoxelGrid;

// Point Transformer backbone of hold/push (nn::PointTransformerConfig without the channel counts, which the
// net kind fixes). `blocks` counts the PointTransformerBlocks after each TransitionDown: the reference's
// blocks [2,3,4,6,3] (which count the TransitionDown too) are [1,2,3,5,2] here.
struct PointBackboneConfig {
  std::vector<int64_t> planes{32, 64, 128, 256, 512};
  std::vector<int64_t> blocks{1, 2, 3, 5, 2};
  std::vector<int64_t> strides{1, 4, 4, 4, 4};
  std::vector<int64_t> nsample{8, 16, 16, 16, 16};
  int64_t share_planes = 8;
  bool operator==(const PointBackboneConfig& o) const {
    return planes == o.planes && blocks == o.blocks && strides == o.strides && nsample == o.nsample &&
           share_planes == o.share_planes;
  }
};

enum class Norm { Batch, Group, None };
const char* norm_name(Norm norm);  // "batch", "group", "none"

// How a U-Net runs: dense 3D convolutions over the whole grid, or sparse ones on the active sites only
// (models/sparse_unet3d.h; the volume nets convert their dense inputs and outputs).
enum class Backend { Dense, Sparse };
const char* backend_name(Backend backend);  // "dense", "sparse"

// Where a sparse U-Net's decoder puts its outputs: on the input's sites (`input_sites`), or also on sites it
// creates, children its occupancy heads predict occupied (`generative`, models/sparse_unet3d.h; the aggregation
// net only, whose H_t can occupy voxels no input occupies).
enum class Decoder { InputSites, Generative };
const char* decoder_name(Decoder decoder);  // "input_sites", "generative"

// 3D U-Net backbone of aggregation/joint: one level per width (widths[0] at full resolution, each further level
// halves the grid), normalisation after every 3x3x3 convolution.
struct UNetBackboneConfig {
  std::vector<int64_t> widths{16, 32, 64};
  Norm norm = Norm::Batch;
  int64_t groups = 8;  // GroupNorm groups (norm = group only); must divide every width
  Backend backend = Backend::Dense;
  // Sparse backend: the active sites are the input's occupied voxels grown by this many voxels (Chebyshev), so
  // outputs can land next to the observed surfaces (the aggregation net's moved parts).
  int64_t site_margin = 0;
  Decoder decoder = Decoder::InputSites;  // sparse backend only
  bool operator==(const UNetBackboneConfig& o) const {
    return widths == o.widths && norm == o.norm && groups == o.groups && backend == o.backend &&
           site_margin == o.site_margin && decoder == o.decoder;
  }
};

// What the push net outputs per point (models/action_nets.h): `flow` (the paper) = a 3D flow whose magnitude is
// the push score; `score_flow` (this project's deviation, train/README.md) = a movability logit + the flow.
enum class PushHead { Flow, ScoreFlow };
const char* push_head_name(PushHead head);  // "flow", "score_flow"

struct ModelConfig {
  NetKind kind = NetKind::Hold;
  VoxelGrid grid;
  PointBackboneConfig point;  // used by hold / push
  UNetBackboneConfig unet;    // used by aggregation / joint
  PushHead push_head = PushHead::Flow;  // push only (YAML key `head` of the push net)

  bool uses_point_backbone() const { return kind == NetKind::Hold || kind == NetKind::Push; }
  // Throws std::runtime_error "<source>: key '<key>': <what>" on an inconsistent value.
  void validate(const std::string& source) const;
  // The single-net YAML form (only the backbone this kind uses); parse_model_config(to_yaml()) == *this.
  std::string to_yaml() const;
  bool operator==(const ModelConfig& o) const;
};

// The four nets of one preset file.
struct ModelPreset {
  ModelConfig hold, push, aggregation, joint;
  const ModelConfig& get(NetKind kind) const;
};

// Single-net form from text; `source` names where it came from in error messages (a file, "<file>: config
// attribute", ...).
ModelConfig parse_model_config(const std::string& yaml_text, const std::string& source);
// Preset form from text / from a file (a missing or unreadable file is an error naming it).
ModelPreset parse_model_preset(const std::string& yaml_text, const std::string& source);
ModelPreset load_model_preset(const std::string& path);

}  // namespace sfa::models
