// The common base of the four SfA nets: a Module that knows its ModelConfig, so it can be checkpointed with it and
// rebuilt from the checkpoint alone (models/model_io.h).
#pragma once
#include <string>

#include "models/model_config.h"
#include "nn/module.h"

namespace sfa::models {

class Net : public nn::Module {
 public:
  NetKind kind() const { return config_.kind; }
  const ModelConfig& config() const { return config_; }

 protected:
  // Validates `config` and checks that it describes a net of kind `expected` (std::invalid_argument otherwise).
  Net(const ModelConfig& config, NetKind expected);

 private:
  ModelConfig config_;
};

}  // namespace sfa::models
