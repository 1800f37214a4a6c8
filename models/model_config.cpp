#include "models/model_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <stdexcept>

#include "core/text_file.h"
#include "core/yaml_section.h"

namespace sfa::models {

const char* net_kind_name(NetKind kind) {
  switch (kind) {
    case NetKind::Hold: return "hold";
    case NetKind::Push: return "push";
    case NetKind::Aggregation: return "aggregation";
    case NetKind::Joint: return "joint";
  }
  return "?";
}

const char* norm_name(Norm norm) {
  switch (norm) {
    case Norm::Batch: return "batch";
    case Norm::Group: return "group";
    case Norm::None: return "none";
  }
  return "?";
}

const char* backend_name(Backend backend) { return backend == Backend::Sparse ? "sparse" : "dense"; }

const char* decoder_name(Decoder decoder) { return decoder == Decoder::Generative ? "generative" : "input_sites"; }

namespace {

constexpr NetKind kAllKinds[] = {NetKind::Hold, NetKind::Push, NetKind::Aggregation, NetKind::Joint};

VoxelGrid parse_grid(core::YamlSection s) {
  VoxelGrid g;
  s.get("resolution", g.resolution);
  std::vector<float> min(g.min.begin(), g.min.end());
  s.get_list("min", min, 3);
  std::copy(min.begin(), min.end(), g.min.begin());
  s.get("extent", g.extent);
  s.finish();
  return g;
}

PointBackboneConfig parse_point(core::YamlSection s) {
  PointBackboneConfig c;
  s.get_list("planes", c.planes);
  s.get_list("blocks", c.blocks);
  s.get_list("strides", c.strides);
  s.get_list("nsample", c.nsample);
  s.get("share_planes", c.share_planes);
  s.finish();
  return c;
}

UNetBackboneConfig parse_unet(core::YamlSection s) {
  UNetBackboneConfig c;
  s.get_list("widths", c.widths);
  std::string norm = norm_name(c.norm);
  s.get("norm", norm);
  if (norm == "batch") c.norm = Norm::Batch;
  else if (norm == "group") c.norm = Norm::Group;
  else if (norm == "none") c.norm = Norm::None;
  else s.fail("norm", "expected one of batch, group, none, got '" + norm + "'");
  s.get("groups", c.groups);
  std::string backend = backend_name(c.backend);
  s.get("backend", backend);
  if (backend == "dense") c.backend = Backend::Dense;
  else if (backend == "sparse") c.backend = Backend::Sparse;
  else s.fail("backend", "expected one of dense, sparse, got '" + backend + "'");
  s.get("site_margin", c.site_margin);
  std::string decoder = decoder_name(c.decoder);
  s.get("decoder", decoder);
  if (decoder == "input_sites") c.decoder = Decoder::InputSites;
  else if (decoder == "generative") c.decoder = Decoder::Generative;
  else s.fail("decoder", "expected one of input_sites, generative, got '" + decoder + "'");
  s.finish();
  return c;
}

// The backbone section of one net (`prefix` is its dotted path, for messages); keys of the other backbone are
// unknown keys. The push net also takes `head`.
void parse_backbone(core::YamlSection& s, ModelConfig& c) {
  if (c.kind == NetKind::Push) {
    std::string head = push_head_name(c.push_head);
    s.get("head", head);
    if (head == "flow") c.push_head = PushHead::Flow;
    else if (head == "score_flow") c.push_head = PushHead::ScoreFlow;
    else s.fail("head", "expected one of flow, score_flow, got '" + head + "'");
  }
  if (c.uses_point_backbone()) {
    s.require("point_transformer");
    c.point = parse_point(s.child("point_transformer"));
  } else {
    s.require("unet");
    c.unet = parse_unet(s.child("unet"));
  }
}

NetKind parse_kind(const std::string& name, const core::YamlSection& s) {
  for (NetKind k : kAllKinds)
    if (name == net_kind_name(k)) return k;
  s.fail("net", "expected one of hold, push, aggregation, joint, got '" + name + "'");
}

void emit_list(YAML::Emitter& out, const std::vector<int64_t>& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (int64_t x : v) out << x;
  out << YAML::EndSeq;
}

}  // namespace

const char* push_head_name(PushHead head) { return head == PushHead::Flow ? "flow" : "score_flow"; }

void ModelConfig::validate(const std::string& source) const {
  auto bad = [&](const std::string& key, const std::string& what) {
    throw std::runtime_error(source + ": key '" + key + "': " + what);
  };
  if (grid.resolution < 1) bad("grid.resolution", "must be >= 1, got " + std::to_string(grid.resolution));
  if (!(grid.extent > 0) || !std::isfinite(grid.extent)) bad("grid.extent", "must be a positive number");
  for (float m : grid.min)
    if (!std::isfinite(m)) bad("grid.min", "must be three finite numbers");
  if (uses_point_backbone()) {
    const auto& p = point;
    const size_t L = p.planes.size();
    const std::string pre = "point_transformer.";
    if (L == 0) bad(pre + "planes", "must not be empty");
    if (p.blocks.size() != L || p.strides.size() != L || p.nsample.size() != L)
      bad(pre + "planes", "planes, blocks, strides and nsample must have the same length (planes has " +
                              std::to_string(L) + ")");
    if (p.share_planes < 1) bad(pre + "share_planes", "must be >= 1");
    for (size_t i = 0; i < L; ++i) {
      const std::string at = "[" + std::to_string(i) + "]";
      if (p.planes[i] < 1 || p.planes[i] % p.share_planes != 0)
        bad(pre + "planes", "planes" + at + " = " + std::to_string(p.planes[i]) +
                                " is not a positive multiple of share_planes = " + std::to_string(p.share_planes));
      if (p.blocks[i] < 0) bad(pre + "blocks", "blocks" + at + " must be >= 0");
      if (p.strides[i] < 1) bad(pre + "strides", "strides" + at + " must be >= 1");
      if (p.nsample[i] < 1) bad(pre + "nsample", "nsample" + at + " must be >= 1");
    }
    // The head predicts on the first level's points: keeping one output per input point needs stride 1 there.
    if (p.strides[0] != 1) bad(pre + "strides", "strides[0] must be 1 (one output per input point)");
  } else {
    const auto& u = unet;
    if (u.widths.empty()) bad("unet.widths", "must not be empty");
    for (size_t i = 0; i < u.widths.size(); ++i) {
      if (u.widths[i] < 1) bad("unet.widths", "widths[" + std::to_string(i) + "] must be >= 1");
      if (u.norm == Norm::Group && (u.groups < 1 || u.widths[i] % u.groups != 0))
        bad("unet.groups", std::to_string(u.groups) + " groups must divide widths[" + std::to_string(i) +
                               "] = " + std::to_string(u.widths[i]));
    }
    if (u.backend == Backend::Sparse && u.norm == Norm::Group)
      bad("unet.norm", "group is not available with backend sparse (use batch or none)");
    if (u.site_margin < 0 || u.site_margin > 16) bad("unet.site_margin", "must be in [0, 16]");
    if (u.decoder == Decoder::Generative) {
      if (u.backend != Backend::Sparse) bad("unet.decoder", "generative needs backend sparse");
      if (kind != NetKind::Aggregation) bad("unet.decoder", "generative is for the aggregation net only");
      if (u.widths.size() < 2) bad("unet.decoder", "generative needs at least 2 levels (widths)");
    }
    const int64_t factor = int64_t{1} << (u.widths.size() - 1);
    if (u.widths.size() > 20 || grid.resolution % factor != 0)
      bad("unet.widths", std::to_string(u.widths.size()) + " levels halve the grid " +
                             std::to_string(u.widths.size() - 1) + " times: grid.resolution " +
                             std::to_string(grid.resolution) + " must be a multiple of " + std::to_string(factor));
  }
}

std::string ModelConfig::to_yaml() const {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "net" << YAML::Value << net_kind_name(kind);
  out << YAML::Key << "grid" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "resolution" << YAML::Value << grid.resolution;
  out << YAML::Key << "min" << YAML::Value << YAML::Flow << YAML::BeginSeq << grid.min[0] << grid.min[1]
      << grid.min[2] << YAML::EndSeq;
  out << YAML::Key << "extent" << YAML::Value << grid.extent;
  out << YAML::EndMap;
  // Written only when not the paper's, so the configs of earlier checkpoints read back unchanged.
  if (kind == NetKind::Push && push_head != PushHead::Flow)
    out << YAML::Key << "head" << YAML::Value << push_head_name(push_head);
  if (uses_point_backbone()) {
    out << YAML::Key << "point_transformer" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "planes" << YAML::Value;
    emit_list(out, point.planes);
    out << YAML::Key << "blocks" << YAML::Value;
    emit_list(out, point.blocks);
    out << YAML::Key << "strides" << YAML::Value;
    emit_list(out, point.strides);
    out << YAML::Key << "nsample" << YAML::Value;
    emit_list(out, point.nsample);
    out << YAML::Key << "share_planes" << YAML::Value << point.share_planes;
    out << YAML::EndMap;
  } else {
    out << YAML::Key << "unet" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "widths" << YAML::Value;
    emit_list(out, unet.widths);
    out << YAML::Key << "norm" << YAML::Value << norm_name(unet.norm);
    out << YAML::Key << "groups" << YAML::Value << unet.groups;
    out << YAML::Key << "backend" << YAML::Value << backend_name(unet.backend);
    out << YAML::Key << "site_margin" << YAML::Value << unet.site_margin;
    // Written only when not the default, so the configs of earlier checkpoints read back unchanged.
    if (unet.decoder != Decoder::InputSites) out << YAML::Key << "decoder" << YAML::Value << decoder_name(unet.decoder);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

bool ModelConfig::operator==(const ModelConfig& o) const {
  if (kind != o.kind || !(grid == o.grid) || push_head != o.push_head) return false;
  return uses_point_backbone() ? point == o.point : unet == o.unet;
}

const ModelConfig& ModelPreset::get(NetKind kind) const {
  switch (kind) {
    case NetKind::Hold: return hold;
    case NetKind::Push: return push;
    case NetKind::Aggregation: return aggregation;
    case NetKind::Joint: return joint;
  }
  throw std::invalid_argument("ModelPreset::get: unknown net kind");
}

ModelConfig parse_model_config(const std::string& text, const std::string& source) {
  const YAML::Node root = core::parse_yaml(text, source);
  core::YamlSection s(root, "", source);
  s.require("net");
  std::string name;
  s.get("net", name);
  ModelConfig c;
  c.kind = parse_kind(name, s);
  s.require("grid");
  c.grid = parse_grid(s.child("grid"));
  parse_backbone(s, c);
  s.finish();
  c.validate(source);
  return c;
}

ModelPreset parse_model_preset(const std::string& text, const std::string& source) {
  const YAML::Node root = core::parse_yaml(text, source);
  core::YamlSection s(root, "", source);
  s.require("grid");
  const VoxelGrid grid = parse_grid(s.child("grid"));
  ModelPreset preset;
  ModelConfig* slots[] = {&preset.hold, &preset.push, &preset.aggregation, &preset.joint};  // kAllKinds order
  for (NetKind kind : kAllKinds) {
    const std::string key = net_kind_name(kind);
    s.require(key);
    core::YamlSection net = s.child(key);
    ModelConfig c;
    c.kind = kind;
    c.grid = grid;
    parse_backbone(net, c);
    net.finish();
    try {
      c.validate(source);
    } catch (const std::runtime_error& e) {  // name the net section the bad value sits in
      const std::string msg = e.what(), head = source + ": key '";
      throw std::runtime_error(msg.rfind(head, 0) == 0 && msg.compare(head.size(), 5, "grid.") != 0
                                   ? head + key + "." + msg.substr(head.size())
                                   : msg);
    }
    *slots[static_cast<int>(kind)] = c;
  }
  s.finish();
  return preset;
}

ModelPreset load_model_preset(const std::string& path) { return parse_model_preset(core::read_text(path), path); }

}  // namespace sfa::models
