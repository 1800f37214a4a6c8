#include "models/net.h"

#include <stdexcept>

namespace sfa::models {

Net::Net(const ModelConfig& config, NetKind expected) : config_(config) {
  if (config.kind != expected)
    throw std::invalid_argument(std::string("cannot build a ") + net_kind_name(expected) + " net from a " +
                                net_kind_name(config.kind) + " config");
  config.validate(std::string(net_kind_name(expected)) + " net config");
}

}  // namespace sfa::models
