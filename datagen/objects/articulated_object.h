// ArticulatedObject: the in-memory form of one object (PartNet-Mobility folder or procedural), already
// normalised into the [-1,1]^3 cube (SPEC §2). Everything downstream (simulation, rendering, labels) reads this.
#pragma once
#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

namespace sfa::datagen {

// Triangle mesh in its link's frame, one RGB colour in [0,1] per face (MTL diffuse colour or texture mean).
struct Mesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> faces;
  std::vector<Eigen::Vector3f> face_colors;  // size == faces.size()
};

struct Link {
  std::string name;
  Mesh visual;                    // all <visual> meshes of the link merged, their <origin> applied
  std::vector<Mesh> collision;    // one piece per <collision> mesh (Bullet makes a convex hull of each)
  int parent_joint = -1;          // index into ArticulatedObject::joints, -1 for the root link
};

enum class JointType { Revolute = 0, Prismatic = 1, Fixed = 2 };  // SPEC §2: 0 revolute, 1 prismatic

struct Joint {
  std::string name;
  JointType type = JointType::Fixed;
  bool continuous = false;        // URDF "continuous": revolute without limits
  int parent_link = -1, child_link = -1;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // child joint frame in the parent link frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();           // unit, in the joint (= child link) frame
  double lower = 0.0, upper = 0.0;                           // ordered lower <= upper; continuous: [-pi, pi]
  bool movable() const { return type != JointType::Fixed; }
};

struct ArticulatedObject {
  std::string id;                 // folder name
  std::string category;           // meta.json model_cat
  std::string source;             // "partnet-mobility" or "procedural"
  std::filesystem::path dir;
  std::vector<Link> links;
  std::vector<Joint> joints;      // topological order: a joint's parent link is reached before its child
  int root_link = 0;
  // Normalisation baked into every vertex and joint origin: p_norm = scale * p_file + offset.
  double scale = 1.0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();

  std::vector<int> movable_joints() const {
    std::vector<int> out;
    for (int j = 0; j < (int)joints.size(); ++j) if (joints[j].movable()) out.push_back(j);
    return out;
  }
};

}  // namespace sfa::datagen
