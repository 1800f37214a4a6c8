#include "datagen/episodes/part_labels.h"

#include <stdexcept>
#include <string>

namespace sfa::datagen {

std::vector<int> owning_joint_of_links(const ArticulatedObject& obj) {
  std::vector<int> owner(obj.links.size(), -1);
  for (size_t l = 0; l < obj.links.size(); ++l) {
    int link = static_cast<int>(l);
    for (size_t guard = 0; guard <= obj.links.size(); ++guard) {
      const int j = obj.links[link].parent_joint;
      if (j < 0) break;
      if (obj.joints.at(j).movable()) {
        owner[l] = j;
        break;
      }
      link = obj.joints[j].parent_link;
      if (guard == obj.links.size())
        throw std::invalid_argument("object '" + obj.id + "': the link tree has a cycle");
    }
  }
  return owner;
}

PartLabels::PartLabels(const ArticulatedObject& obj)
    : owner_(owning_joint_of_links(obj)), discovery_index_(obj.joints.size(), -1) {}

bool PartLabels::discover(int joint) {
  if (discovery_index_.at(joint) >= 0) return false;
  discovery_index_[joint] = static_cast<int>(order_.size());
  order_.push_back(joint);
  return true;
}

uint8_t PartLabels::joint_label(int joint) const {
  const int k = discovery_index_.at(joint);
  return static_cast<uint8_t>(k >= 0 && k < kMaxTrackedParts ? 2 + k : 1);
}

uint8_t PartLabels::link_label(int link) const {
  const int j = owner_.at(link);
  return j < 0 ? uint8_t{1} : joint_label(j);
}

std::vector<uint8_t> PartLabels::link_labels() const {
  std::vector<uint8_t> out(owner_.size());
  for (size_t l = 0; l < owner_.size(); ++l) out[l] = link_label(static_cast<int>(l));
  return out;
}

}  // namespace sfa::datagen
