// Checks done on a URDF's text before urdfdom sees it. urdfdom (and the TinyXML under it) parse recursively and
// read numbers leniently, so a deeply nested file crashes them and "nan", "inf" or 1e300 get through; the checks
// here turn every such input into one error naming the file (and line).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace sfa::datagen {

inline constexpr int kMaxUrdfNesting = 64;           // PartNet-Mobility URDFs nest 5 elements deep
inline constexpr double kMaxUrdfMagnitude = 1e6;     // |xyz|, |rpy|, |scale|, sizes, limits (file units / rad)

// Throws "<file>: XML nesting deeper than 64 elements (line L)". A linear scan of the raw text (comments, CDATA,
// quoted attribute values skipped), done before any recursive parser runs.
void check_xml_nesting(const std::string& xml, const std::filesystem::path& file, int max_depth = kMaxUrdfNesting);

struct RawUrdf {
  std::vector<std::string> joint_order;  // joint names in file order (used to keep a stable joint order)
  std::string xml_for_urdfdom;           // the document with <limit> completed (see check_raw_urdf)
};

// Parses with TinyXML (after check_xml_nesting) and checks:
// - malformed XML, a root element other than <robot>, floating / planar joints;
// - every numeric attribute urdfdom reads (origin xyz/rpy, mesh scale, axis xyz, limit lower/upper/effort/velocity,
//   box size, cylinder radius/length, sphere radius, color rgba) has the right count of finite numbers, within
//   kMaxUrdfMagnitude; scale components are nonzero, primitive sizes positive, rgba in [0, 1];
// - a movable joint has an <axis xyz> (urdfdom silently defaults it to (1,0,0));
// - no link is the child of two joints.
// urdfdom 3 rejects a <limit> without effort/velocity, which PartNet-Mobility files never write; they mean nothing
// for a kinematic model, so they are filled in as 0 in xml_for_urdfdom.
RawUrdf check_raw_urdf(const std::string& xml, const std::filesystem::path& file);

}  // namespace sfa::datagen
