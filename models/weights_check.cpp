#include "models/weights_check.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>

#include "models/model_io.h"
#include "models/sha256.h"

namespace sfa::models {

namespace fs = std::filesystem;

namespace {

std::string grid_text(const VoxelGrid& g) {
  std::ostringstream s;
  s << "v=" << g.resolution << " min=(" << g.min[0] << "," << g.min[1] << "," << g.min[2] << ") extent=" << g.extent;
  return s.str();
}

// Preset name -> preset, every *.yaml of the folder that parses as a preset (others are not presets).
std::map<std::string, ModelPreset> read_presets(const std::string& dir) {
  std::map<std::string, ModelPreset> out;
  std::error_code ec;
  if (dir.empty() || !fs::is_directory(dir, ec)) return out;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() != ".yaml") continue;
    try {
      out.emplace(e.path().stem().string(), load_model_preset(e.path().string()));
    } catch (const std::exception&) {
    }
  }
  return out;
}

}  // namespace

std::vector<CheckpointSummary> check_weights(const std::string& dir, const std::string& presets_dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::runtime_error(dir + ": not a folder of weights");
  const std::map<std::string, ModelPreset> presets = read_presets(presets_dir);
  std::vector<CheckpointSummary> rows;
  for (NetKind kind : {NetKind::Hold, NetKind::Push, NetKind::Aggregation, NetKind::Joint}) {
    CheckpointSummary r;
    r.path = (fs::path(dir) / (std::string(net_kind_name(kind)) + ".h5")).string();
    r.kind = kind;
    if (!fs::is_regular_file(r.path, ec))
      throw std::runtime_error(r.path + ": missing (a weights folder holds hold.h5, push.h5, aggregation.h5, "
                                        "joint.h5 from sfa train ... --export)");
    std::shared_ptr<Net> net;
    try {
      net = load_model(r.path);
    } catch (const std::exception& e) {
      const std::string what = e.what();
      throw std::runtime_error(what.rfind(r.path, 0) == 0 ? what : r.path + ": " + what);
    }
    if (net->kind() != kind)
      throw std::runtime_error(r.path + ": holds a " + net_kind_name(net->kind()) + " net, expected " +
                               net_kind_name(kind));
    r.config = net->config();
    if (!rows.empty() && !(r.config.grid == rows.front().config.grid))
      throw std::runtime_error(r.path + ": grid " + grid_text(r.config.grid) + " differs from " + rows.front().path +
                               "'s " + grid_text(rows.front().config.grid) + " (the nets must share one grid)");
    for (const Tensor& p : net->parameters()) r.parameters += p.numel();
    r.preset = "custom";
    for (const auto& [name, preset] : presets)
      if (preset.get(kind) == r.config) {
        r.preset = name;
        break;
      }
    r.bytes = static_cast<int64_t>(fs::file_size(r.path, ec));
    r.sha256 = sha256_file(r.path);
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string format_weights_table(const std::vector<CheckpointSummary>& rows) {
  std::ostringstream s;
  size_t width = 4;
  for (const CheckpointSummary& r : rows) width = std::max(width, r.path.size());
  auto pad = [](std::string t, size_t w) { return t.size() < w ? t + std::string(w - t.size(), ' ') : t; };
  s << pad("file", width) << "  " << pad("net", 11) << "  " << pad("preset", 9) << "  " << pad("grid", 34) << "  "
    << pad("parameters", 10) << "  " << pad("MB", 6) << "  sha256\n";
  for (const CheckpointSummary& r : rows) {
    std::ostringstream mb;
    mb.precision(2);
    mb << std::fixed << static_cast<double>(r.bytes) / (1024.0 * 1024.0);
    s << pad(r.path, width) << "  " << pad(net_kind_name(r.kind), 11) << "  " << pad(r.preset, 9) << "  "
      << pad(grid_text(r.config.grid), 34) << "  " << pad(std::to_string(r.parameters), 10) << "  "
      << pad(mb.str(), 6) << "  " << r.sha256 << "\n";
  }
  return s.str();
}

}  // namespace sfa::models
