#include "datagen/observe/estimate_normals.h"

#include <omp.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace sfa::datagen {

void estimate_normals(LabeledCloud& cloud, const std::vector<Camera>& cameras, const NormalConfig& config) {
  cloud.normal.clear();
  cloud.validate("estimate_normals");
  if (cloud.size() < 3)
    throw std::invalid_argument("estimate_normals: need at least 3 points, got " + std::to_string(cloud.size()));
  if (config.neighbours < 3)
    throw std::invalid_argument("estimate_normals: neighbours must be >= 3, got " + std::to_string(config.neighbours));
  for (size_t i = 0; i < cloud.size(); ++i)
    if (cloud.camera[i] < 0 || cloud.camera[i] >= static_cast<int>(cameras.size()))
      throw std::invalid_argument("estimate_normals: point " + std::to_string(i) + " names camera " +
                                  std::to_string(cloud.camera[i]) + " but there are " +
                                  std::to_string(cameras.size()));

  auto points = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  points->resize(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) (*points)[i].getVector3fMap() = cloud.xyz[i];
  points->is_dense = true;  // validated finite above

  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> estimator(static_cast<unsigned>(omp_get_max_threads()));
  estimator.setInputCloud(points);
  // Unsorted kNN results: the covariance does not depend on neighbour order, and sorting costs time.
  estimator.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>(/*sorted=*/false));
  estimator.setKSearch(std::min<int>(config.neighbours, static_cast<int>(cloud.size())));
  pcl::PointCloud<pcl::Normal> normals;
  estimator.compute(normals);

  cloud.normal.resize(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f to_camera = (cameras[cloud.camera[i]].position().cast<float>() - cloud.xyz[i]).normalized();
    Eigen::Vector3f n = normals[i].getNormalVector3fMap();
    if (!n.allFinite() || n.squaredNorm() < 1e-12f) {
      n = to_camera;
    } else {
      n.normalize();
      if (n.dot(to_camera) < 0) n = -n;
    }
    cloud.normal[i] = n;
  }
}

}  // namespace sfa::datagen
