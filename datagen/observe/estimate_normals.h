// Surface normals from the points alone (real RGB-D data has no renderer normals, SPEC §3): PCL's
// NormalEstimationOMP (PCA of the k nearest neighbours), each normal then turned towards the camera that saw
// the point. PCL itself can only orient towards one viewpoint, and the fused cloud has K of them.
#pragma once
#include <vector>

#include "datagen/observe/labeled_cloud.h"
#include "datagen/render/camera.h"

namespace sfa::datagen {

struct NormalConfig {
  int neighbours = 16;  // k of the kNN; clamped to the cloud size
};

// Fills cloud.normal (unit vectors). A point whose neighbourhood is degenerate (PCL returns NaN) gets the
// unit vector towards its camera. Throws std::invalid_argument on an empty / non-finite cloud, fewer than 3
// points, or a camera index outside `cameras`.
void estimate_normals(LabeledCloud& cloud, const std::vector<Camera>& cameras, const NormalConfig& config = {});

}  // namespace sfa::datagen
