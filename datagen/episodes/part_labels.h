// Discovery bookkeeping and part labels (SPEC §2): 0 free space, 1 the base and every part not yet discovered,
// 2..6 the discovered parts in the order they were first moved; a sixth or later discovered part keeps label 1
// (d = 7 channels track at most 5 movable parts).
// A "part" is a movable joint and every link that rides on it without another movable joint in between; links
// attached to the root through fixed joints only belong to the base.
#pragma once
#include <cstdint>
#include <vector>

#include "datagen/objects/articulated_object.h"

namespace sfa::datagen {

inline constexpr int kMaxTrackedParts = 5;  // d - 2

// For every link, the nearest movable joint on its path to the root, or -1 (base).
std::vector<int> owning_joint_of_links(const ArticulatedObject& obj);

class PartLabels {
 public:
  explicit PartLabels(const ArticulatedObject& obj);
  // Marks `joint` as moved; returns true when this is its first move (it is discovered now).
  bool discover(int joint);
  bool discovered(int joint) const { return discovery_index_.at(joint) >= 0; }
  // 1 for the base and undiscovered parts, 2 + discovery index for the first 5 discovered, 1 beyond.
  uint8_t joint_label(int joint) const;
  uint8_t link_label(int link) const;
  std::vector<uint8_t> link_labels() const;
  const std::vector<int>& discovery_order() const { return order_; }
  const std::vector<int>& owner() const { return owner_; }

 private:
  std::vector<int> owner_;            // per link
  std::vector<int> discovery_index_;  // per joint, -1 until moved
  std::vector<int> order_;
};

}  // namespace sfa::datagen
