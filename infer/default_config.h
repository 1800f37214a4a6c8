// The settings `sfa infer` and `sfa demo` observe with when no --datagen-config is given: the cpu-small datagen
// preset (configs/datagen/cpu-small.yaml, embedded into the binary at build time), i.e. the cameras, image
// size, point count and normals the shipped nets were trained on.
#pragma once
#include <filesystem>

#include "datagen/episodes/datagen_config.h"

namespace sfa::infer {

const char* embedded_datagen_config_yaml();
datagen::DatagenConfig default_datagen_config();

// The weights folder used when --weights is not given: ./weights when it holds checkpoints, else the source
// tree's weights/ (where the shipped checkpoints live).
std::filesystem::path default_weights_dir();

}  // namespace sfa::infer
