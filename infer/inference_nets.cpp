#include "infer/inference_nets.h"

#include <sstream>
#include <stdexcept>

#include "models/model_io.h"

namespace sfa::infer {
namespace {

std::string grid_text(const models::VoxelGrid& g) {
  std::ostringstream s;
  s << "resolution " << g.resolution << ", min [" << g.min[0] << ", " << g.min[1] << ", " << g.min[2]
    << "], extent " << g.extent;
  return s.str();
}

template <class N>
std::shared_ptr<N> load_net(const std::filesystem::path& dir, const char* name) {
  const std::filesystem::path file = dir / (std::string(name) + ".h5");
  if (!std::filesystem::is_regular_file(file))
    throw std::runtime_error(file.string() + ": missing (a weights folder holds hold.h5, push.h5, aggregation.h5 "
                             "and joint.h5, as `sfa train ... --export DIR` writes them)");
  std::shared_ptr<N> net = models::load_model_as<N>(file.string());
  net->eval();
  return net;
}

}  // namespace

InferenceNets load_inference_nets(const std::filesystem::path& dir) {
  if (!std::filesystem::is_directory(dir))
    throw std::runtime_error(dir.string() + ": not a weights folder (no such directory)");
  InferenceNets nets;
  nets.hold = load_net<models::HoldNet>(dir, "hold");
  nets.push = load_net<models::PushNet>(dir, "push");
  nets.aggregation = load_net<models::AggregationNet>(dir, "aggregation");
  nets.joint = load_net<models::JointNet>(dir, "joint");
  const models::VoxelGrid& g = nets.grid();
  const std::pair<const char*, const models::VoxelGrid*> others[] = {
      {"hold", &nets.hold->config().grid}, {"push", &nets.push->config().grid}, {"joint", &nets.joint->config().grid}};
  for (const auto& [name, other] : others)
    if (!(*other == g))
      throw std::runtime_error((dir / (std::string(name) + ".h5")).string() + ": voxel grid (" + grid_text(*other) +
                               ") differs from aggregation.h5's (" + grid_text(g) + ")");
  return nets;
}

}  // namespace sfa::infer
