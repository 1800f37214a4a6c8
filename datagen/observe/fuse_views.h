// Back-projects every hit pixel of every view into one world-frame cloud (views in order, pixels row-major),
// keeping the pixel's colour, link id and the camera index.
#pragma once
#include <vector>

#include "datagen/observe/labeled_cloud.h"
#include "datagen/render/rasterizer.h"

namespace sfa::datagen {

// Throws std::invalid_argument when views and cameras differ in number or a view's size is not its camera's.
LabeledCloud fuse_views(const std::vector<RenderedView>& views, const std::vector<Camera>& cameras);

}  // namespace sfa::datagen
