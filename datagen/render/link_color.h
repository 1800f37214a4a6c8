// A distinct, saturated display colour per link id (sfa inspect, inference pictures and URDF materials).
#pragma once
#include <Eigen/Core>

namespace sfa::datagen {

// id >= 0; the same id always gets the same colour (black for a negative id).
Eigen::Vector3f link_color(int link);

}  // namespace sfa::datagen
