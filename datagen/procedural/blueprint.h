// Blueprint: a procedural object before it is written to disk — convex pieces grouped into links, one joint per
// movable link connecting it to the body, materials. All positions are in the object frame at the rest state
// (every joint at q = 0): Z up, front = +X. Every movable link hangs directly off the body (a depth-1 tree), which
// is true of all 17 categories and keeps "every reachable state" a per-joint question.
#pragma once
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "datagen/objects/articulated_object.h"
#include "datagen/procedural/geometry.h"

namespace sfa::datagen::procedural {

struct Material {
  std::string name;
  Vec3 rgb;  // diffuse colour in [0,1]
};

struct BlueprintLink {
  std::string semantic;        // PartNet-Mobility part label, written to semantics.txt ("drawer", "door", "lid", ...)
  std::vector<Piece> pieces;
  JointType joint = JointType::Fixed;  // links[0] (the body) is fixed to the world
  Vec3 pivot = Vec3::Zero();   // revolute: a point on the axis; prismatic: the link frame origin (any point)
  Vec3 axis = Vec3::UnitX();   // unit; q > 0 opens the part
  double lower = 0.0, upper = 0.0;  // lower <= 0 <= upper: q = 0 is the rest ("closed") state
};

struct Blueprint {
  std::string category;
  uint64_t seed = 0;
  std::string body_kind = "heavy";  // semantics.txt word for the body: "heavy" (furniture) or "free" (hand-held)
  std::string body_semantic = "body";
  std::vector<Material> materials;
  // links[0] = body. A deque: builders hold a reference to the body's pieces while appending parts.
  std::deque<BlueprintLink> links;

  int add_material(const std::string& name, const Vec3& rgb) {
    materials.push_back({name, rgb.cwiseMax(0.0).cwiseMin(1.0)});
    return (int)materials.size() - 1;
  }
  BlueprintLink& body() { return links.at(0); }
  int movable_count() const { return (int)links.size() - 1; }
};

}  // namespace sfa::datagen::procedural
