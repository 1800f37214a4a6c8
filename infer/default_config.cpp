#include "infer/default_config.h"

namespace sfa::infer {

datagen::DatagenConfig default_datagen_config() {
  return datagen::parse_datagen_config(embedded_datagen_config_yaml(), "embedded configs/datagen/cpu-small.yaml");
}

std::filesystem::path default_weights_dir() {
  const std::filesystem::path local = "weights";
  if (std::filesystem::is_regular_file(local / "hold.h5")) return local;
  return std::filesystem::path(SFA_SOURCE_DIR) / "weights";
}

}  // namespace sfa::infer
