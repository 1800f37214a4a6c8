// The display colour of a history part label (SPEC §2), shared by result.png and the URDF's <material>, so a part
// has the same colour everywhere: 0 (free space) light grey, 1 (base) grey-blue, 2.. strong distinct hues.
#pragma once
#include <Eigen/Core>

#include "core/image.h"
#include "datagen/render/link_color.h"

namespace sfa::infer {

inline Eigen::Vector3f part_color(int label) {
  return label <= 0 ? Eigen::Vector3f(0.8f, 0.8f, 0.8f) : datagen::link_color(label - 1);
}

}  // namespace sfa::infer
