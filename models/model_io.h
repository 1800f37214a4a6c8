// Building a net from its config and the round trip through an HDF5 checkpoint (nn/checkpoint.h): the checkpoint's
// `config` attribute holds ModelConfig::to_yaml(), so load_model(path) needs nothing but the file.
#pragma once
#include <memory>
#include <stdexcept>
#include <string>

#include "models/action_nets.h"
#include "models/model_config.h"
#include "models/net.h"
#include "models/volume_nets.h"
#include "nn/init.h"
#include "nn/optim.h"

namespace sfa::models {

// The net of config.kind, initialised from `rng` (PyTorch's default initialisation), in training mode.
std::shared_ptr<Net> build_model(const ModelConfig& config, nn::Rng& rng);

// Parameters, buffers and the config (and, when given, the optimizer state and training step), written
// atomically (temp file + rename).
void save_model(const std::string& path, const Net& net, const nn::Optimizer* optimizer = nullptr,
                int64_t train_step = -1);

// The net a checkpoint describes: config parsed from its `config` attribute (errors name the file), net built,
// every parameter and buffer loaded (a missing or mis-shaped one is an error naming the file), eval mode.
std::shared_ptr<Net> load_model(const std::string& path);

// load_model, then a check that the file holds a net of type N (HoldNet, PushNet, AggregationNet, JointNet).
template <class N>
std::shared_ptr<N> load_model_as(const std::string& path) {
  std::shared_ptr<Net> net = load_model(path);
  auto typed = std::dynamic_pointer_cast<N>(net);
  if (!typed)
    throw std::invalid_argument(path + ": holds a " + net_kind_name(net->kind()) +
                                " net, not the one asked for");
  return typed;
}

}  // namespace sfa::models
