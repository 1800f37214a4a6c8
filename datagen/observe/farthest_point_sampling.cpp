#include "datagen/observe/farthest_point_sampling.h"

#include <pcl/filters/farthest_point_sampling.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <stdexcept>
#include <string>

namespace sfa::datagen {

std::vector<int> farthest_point_sampling(const std::vector<Eigen::Vector3f>& xyz, int count, uint32_t seed) {
  if (count <= 0) throw std::invalid_argument("farthest_point_sampling: count must be positive");
  if (xyz.empty()) throw std::invalid_argument("farthest_point_sampling: the point cloud is empty");
  for (size_t i = 0; i < xyz.size(); ++i)
    if (!xyz[i].allFinite())
      throw std::invalid_argument("farthest_point_sampling: point " + std::to_string(i) + " is not finite");

  const int size = static_cast<int>(xyz.size());
  if (size <= count) {  // PCL throws when asked for more points than there are
    std::vector<int> all(count);
    for (int i = 0; i < count; ++i) all[i] = i % size;
    return all;
  }
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(xyz.size());
  for (size_t i = 0; i < xyz.size(); ++i) (*cloud)[i].getVector3fMap() = xyz[i];
  pcl::FarthestPointSampling<pcl::PointXYZ> sampler;
  sampler.setInputCloud(cloud);
  sampler.setSample(static_cast<std::size_t>(count));
  sampler.setSeed(seed);
  pcl::Indices picked;
  sampler.filter(picked);
  return std::vector<int>(picked.begin(), picked.end());
}

}  // namespace sfa::datagen
