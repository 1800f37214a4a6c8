#include "models/model_io.h"

#include "nn/checkpoint.h"

namespace sfa::models {

std::shared_ptr<Net> build_model(const ModelConfig& config, nn::Rng& rng) {
  switch (config.kind) {
    case NetKind::Hold: return std::make_shared<HoldNet>(config, rng);
    case NetKind::Push: return std::make_shared<PushNet>(config, rng);
    case NetKind::Aggregation: return std::make_shared<AggregationNet>(config, rng);
    case NetKind::Joint: return std::make_shared<JointNet>(config, rng);
  }
  throw std::invalid_argument("build_model: unknown net kind");
}

void save_model(const std::string& path, const Net& net, const nn::Optimizer* optimizer, int64_t train_step) {
  nn::CheckpointMeta meta;
  meta.config = net.config().to_yaml();
  meta.train_step = train_step;
  nn::save_checkpoint(path, net, meta, optimizer);
}

std::shared_ptr<Net> load_model(const std::string& path) {
  const nn::CheckpointMeta meta = nn::read_checkpoint_meta(path);
  if (meta.config.empty()) throw std::runtime_error(path + ": checkpoint has no model config attribute");
  const ModelConfig config = parse_model_config(meta.config, path + ": config attribute");
  nn::Rng rng(0);  // every weight is overwritten by the checkpoint
  std::shared_ptr<Net> net = build_model(config, rng);
  try {
    nn::load_checkpoint(path, *net);
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    throw std::invalid_argument(msg.find(path) == std::string::npos ? path + ": " + msg : msg);
  }
  net->eval();
  return net;
}

}  // namespace sfa::models
