// Model configs: the presets' values, the YAML round trip, and one clear error per kind of bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "models/model_config.h"

using namespace sfa::models;

namespace {

const std::string kConfigDir = std::string(SFA_TEST_DATA) + "/../../configs/models/";

// A valid preset with small nets; tests edit one line of it.
const char* kSmallPreset = R"(grid:
  resolution: 16
  min: [-1.5, -1.5, -1.5]
  extent: 3.0
hold:
  point_transformer:
    planes: [16, 32]
    blocks: [1, 1]
    strides: [1, 4]
    nsample: [8, 8]
    share_planes: 8
push:
  point_transformer:
    planes: [8, 16]
    blocks: [0, 1]
    strides: [1, 2]
    nsample: [4, 8]
    share_planes: 4
aggregation:
  unet:
    widths: [8, 16]
    norm: group
    groups: 4
joint:
  unet:
    widths: [8]
    norm: none
)";

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test setup: '" + from + "' not in the preset");
  return text.replace(at, from.size(), to);
}

std::string preset_error(const std::string& text) {
  try {
    parse_model_preset(text, "test.yaml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

std::string config_error(const std::string& text) {
  try {
    parse_model_config(text, "net.yaml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(ModelConfig, CpuSmallPresetValues) {
  const ModelPreset p = load_model_preset(kConfigDir + "cpu-small.yaml");
  EXPECT_EQ(p.hold.kind, NetKind::Hold);
  EXPECT_EQ(p.joint.kind, NetKind::Joint);
  EXPECT_EQ(p.hold.grid.resolution, 48);
  EXPECT_EQ(p.hold.grid.min, Eigen::Vector3f(-1.5f, -1.5f, -1.5f));
  EXPECT_EQ(p.hold.grid.extent, 3.0f);
  EXPECT_EQ(p.hold.point.planes, (std::vector<int64_t>{16, 32, 64, 128}));
  EXPECT_EQ(p.hold.point.strides, (std::vector<int64_t>{1, 4, 4, 4}));
  EXPECT_EQ(p.push.point, p.hold.point);  // the YAML anchor shares the backbone
  EXPECT_EQ(p.push.push_head, PushHead::ScoreFlow);
  EXPECT_EQ(p.aggregation.unet.widths, (std::vector<int64_t>{16, 32, 64}));
  EXPECT_EQ(p.aggregation.unet.norm, Norm::Batch);
  EXPECT_EQ(p.aggregation.unet.backend, Backend::Sparse);
  EXPECT_EQ(p.aggregation.unet.site_margin, 0);
  EXPECT_EQ(p.joint.unet.widths, p.aggregation.unet.widths);
  EXPECT_EQ(p.joint.unet.backend, Backend::Sparse);
  EXPECT_EQ(p.joint.unet.site_margin, 1);
  EXPECT_EQ(p.joint.grid, p.hold.grid);
}

TEST(ModelConfig, PaperPresetHasTheReferenceWidths) {
  const ModelPreset p = load_model_preset(kConfigDir + "paper.yaml");
  EXPECT_EQ(p.hold.grid.resolution, 96);
  EXPECT_EQ(p.hold.point.planes, (std::vector<int64_t>{32, 64, 128, 256, 512}));
  EXPECT_EQ(p.hold.point.blocks, (std::vector<int64_t>{1, 2, 3, 5, 2}));
  EXPECT_EQ(p.hold.point.strides, (std::vector<int64_t>{1, 4, 4, 4, 4}));
  EXPECT_EQ(p.hold.point.nsample, (std::vector<int64_t>{8, 16, 16, 16, 16}));
  EXPECT_EQ(p.hold.point.share_planes, 8);
  EXPECT_EQ(p.push.point, p.hold.point);
  EXPECT_EQ(p.push.push_head, PushHead::Flow);  // the paper's
  EXPECT_EQ(p.aggregation.unet.widths, (std::vector<int64_t>{32, 64, 128, 256}));
  EXPECT_EQ(p.joint.unet.widths, p.aggregation.unet.widths);
  EXPECT_EQ(p.aggregation.unet.backend, Backend::Sparse);
  EXPECT_EQ(p.joint.unet.backend, Backend::Sparse);
}

TEST(ModelConfig, PresetSectionsAreIndependent) {
  const ModelPreset p = parse_model_preset(kSmallPreset, "test.yaml");
  EXPECT_EQ(p.push.point.planes, (std::vector<int64_t>{8, 16}));
  EXPECT_EQ(p.push.point.blocks, (std::vector<int64_t>{0, 1}));
  EXPECT_EQ(p.push.point.share_planes, 4);
  EXPECT_EQ(p.aggregation.unet.norm, Norm::Group);
  EXPECT_EQ(p.aggregation.unet.groups, 4);
  EXPECT_EQ(p.joint.unet.widths, (std::vector<int64_t>{8}));
  EXPECT_EQ(p.joint.unet.norm, Norm::None);
}

TEST(ModelConfig, SingleNetYamlRoundTrip) {
  const ModelPreset p = parse_model_preset(replace(kSmallPreset, "extent: 3.0", "extent: 3.1"), "test.yaml");
  for (const ModelConfig* c : {&p.hold, &p.push, &p.aggregation, &p.joint}) {
    const std::string text = c->to_yaml();
    const ModelConfig back = parse_model_config(text, "roundtrip");
    EXPECT_TRUE(back == *c) << text;
    EXPECT_EQ(back.grid.extent, 3.1f);
    EXPECT_EQ(back.to_yaml(), text);
  }
  // The push head: written only when not the paper's flow; parsed back; only the push net takes the key.
  EXPECT_EQ(p.push.to_yaml().find("head"), std::string::npos);
  ModelConfig scored = p.push;
  scored.push_head = PushHead::ScoreFlow;
  const std::string text = scored.to_yaml();
  EXPECT_NE(text.find("head: score_flow"), std::string::npos);
  EXPECT_TRUE(parse_model_config(text, "roundtrip") == scored);
  EXPECT_FALSE(parse_model_config(text, "roundtrip") == p.push);
  EXPECT_THROW(parse_model_config(replace(text, "score_flow", "magnitude"), "bad"), std::runtime_error);
  EXPECT_THROW(parse_model_config(replace(text, "net: push", "net: hold"), "bad"), std::runtime_error);
  // Only the backbone of the net's kind is written.
  EXPECT_EQ(p.hold.to_yaml().find("unet"), std::string::npos);
  EXPECT_NE(p.joint.to_yaml().find("net: joint"), std::string::npos);
}

TEST(ModelConfig, ErrorsNameTheSourceAndKey) {
  EXPECT_EQ(preset_error(replace(kSmallPreset, "    share_planes: 8\n", "    share_planes: 8\n    width: 3\n")),
            "test.yaml: key 'hold.point_transformer.width' (line 12): unknown key");
  EXPECT_EQ(preset_error(replace(kSmallPreset, "resolution: 16", "resolution: big")),
            "test.yaml: key 'grid.resolution' (line 2): expected an integer, got 'big'");
  EXPECT_EQ(preset_error(replace(kSmallPreset, "planes: [16, 32]", "planes: 16")),
            "test.yaml: key 'hold.point_transformer.planes' (line 7): expected a non-empty list of integers");
  EXPECT_EQ(preset_error(replace(kSmallPreset, "min: [-1.5, -1.5, -1.5]", "min: [-1.5, -1.5]")),
            "test.yaml: key 'grid.min' (line 3): expected 3 values, got 2");
  EXPECT_EQ(preset_error(replace(kSmallPreset, "norm: group", "norm: layer")),
            "test.yaml: key 'aggregation.unet.norm' (line 22): expected one of batch, group, none, got 'layer'");
  EXPECT_EQ(preset_error(replace(kSmallPreset, "blocks: [1, 1]", "blocks: [1, 1, 1]")),
            "test.yaml: key 'hold.point_transformer.planes': planes, blocks, strides and nsample must have the "
            "same length (planes has 2)");
  EXPECT_EQ(preset_error(replace(kSmallPreset, "strides: [1, 4]", "strides: [2, 4]")),
            "test.yaml: key 'hold.point_transformer.strides': strides[0] must be 1 (one output per input point)");
  EXPECT_EQ(preset_error(replace(kSmallPreset, "planes: [16, 32]", "planes: [16, 36]")),
            "test.yaml: key 'hold.point_transformer.planes': planes[1] = 36 is not a positive multiple of "
            "share_planes = 8");
  EXPECT_EQ(preset_error(replace(kSmallPreset, "groups: 4", "groups: 3")),
            "test.yaml: key 'aggregation.unet.groups': 3 groups must divide widths[0] = 8");
  // 3 levels halve a 16^3 grid twice: fine; 5 levels need a multiple of 16 — 16 is; 6 levels need 32.
  EXPECT_EQ(preset_error(replace(kSmallPreset, "widths: [8, 16]", "widths: [8, 8, 8, 8, 8, 8]")),
            "test.yaml: key 'aggregation.unet.widths': 6 levels halve the grid 5 times: grid.resolution 16 must "
            "be a multiple of 32");
  EXPECT_EQ(preset_error(replace(kSmallPreset, "resolution: 16", "resolution: 0")),
            "test.yaml: key 'grid.resolution': must be >= 1, got 0");
  EXPECT_EQ(preset_error(replace(kSmallPreset, "joint:\n  unet:\n    widths: [8]\n    norm: none\n", "")),
            "test.yaml: key 'joint' (line 1): missing");
  EXPECT_EQ(preset_error(replace(kSmallPreset, "hold:\n  point_transformer:", "hold:\n  unet:")),
            "test.yaml: key 'hold.point_transformer' (line 6): missing");
  EXPECT_EQ(preset_error(replace(kSmallPreset, "grid:", "grids:")), "test.yaml: key 'grid' (line 1): missing");
  EXPECT_EQ(preset_error("grid: [1, 2"), "test.yaml: not valid YAML: yaml-cpp: error at line 1, column 1: end of "
                                         "sequence flow not found");
  EXPECT_EQ(preset_error(""), "test.yaml: empty (no settings in the file)");
}

TEST(ModelConfig, SingleNetErrors) {
  const std::string good = parse_model_preset(kSmallPreset, "test.yaml").aggregation.to_yaml();
  EXPECT_EQ(config_error(replace(good, "net: aggregation", "net: segmentation")),
            "net.yaml: key 'net' (line 1): expected one of hold, push, aggregation, joint, got 'segmentation'");
  EXPECT_EQ(config_error(replace(good, "net: aggregation\n", "")), "net.yaml: key 'net' (line 1): missing");
  EXPECT_EQ(config_error(good + "seed: 3\n"), "net.yaml: key 'seed' (line " +
                                                  std::to_string(std::count(good.begin(), good.end(), '\n') + 1) +
                                                  "): unknown key");
  // A hold config with a U-Net backbone: the point backbone is missing (and `unet` would be unknown).
  EXPECT_EQ(config_error(replace(good, "net: aggregation", "net: hold")), "net.yaml: key 'point_transformer' (line 1): missing");
}

TEST(ModelConfig, MissingPresetFile) {
  try {
    load_model_preset("/nonexistent/models.yaml");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/models.yaml: cannot read");
  }
}
