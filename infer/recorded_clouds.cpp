#include "infer/recorded_clouds.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <set>
#include <stdexcept>

namespace sfa::infer {

std::vector<std::filesystem::path> list_recorded_clouds(const std::filesystem::path& dir) {
  if (!std::filesystem::is_directory(dir))
    throw std::runtime_error(dir.string() + ": not a folder of recorded point clouds");
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (e.is_regular_file() && (ext == ".ply" || ext == ".pcd")) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.size() < 2)
    throw std::runtime_error(dir.string() + ": holds " + std::to_string(files.size()) +
                             " .ply/.pcd clouds; needs the observation before the first action and at least one after");
  return files;
}

RecordedCloud read_recorded_cloud(const std::filesystem::path& file) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // our messages, not PCL's warnings
  pcl::PCLPointCloud2 blob;
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  int rc = -1;
  try {
    rc = ext == ".pcd" ? pcl::io::loadPCDFile(file.string(), blob) : pcl::io::loadPLYFile(file.string(), blob);
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": unreadable point cloud (" + e.what() + ")");
  }
  if (rc < 0) throw std::runtime_error(file.string() + ": unreadable point cloud (PCL could not parse it)");
  std::set<std::string> fields;
  for (const auto& f : blob.fields) fields.insert(f.name);
  for (const char* f : {"x", "y", "z"})
    if (!fields.count(f)) throw std::runtime_error(file.string() + ": no '" + f + "' field");
  const bool packed = fields.count("rgb") || fields.count("rgba");
  const bool split = fields.count("r") || fields.count("red");
  if (!packed && !split) throw std::runtime_error(file.string() + ": no colour field (rgb, rgba or red/green/blue)");
  const bool normals = fields.count("normal_x") && fields.count("normal_y") && fields.count("normal_z");
  pcl::PointCloud<pcl::PointXYZRGBNormal> cloud;
  pcl::fromPCLPointCloud2(blob, cloud);
  if (cloud.empty()) throw std::runtime_error(file.string() + ": the point cloud is empty");
  RecordedCloud out;
  out.xyz.reserve(cloud.size());
  out.rgb.reserve(cloud.size());
  for (const auto& p : cloud) {
    out.xyz.emplace_back(p.x, p.y, p.z);
    out.rgb.emplace_back(p.r / 255.0f, p.g / 255.0f, p.b / 255.0f);
    if (normals) out.normal.emplace_back(p.normal_x, p.normal_y, p.normal_z);
  }
  return out;
}

}  // namespace sfa::infer
