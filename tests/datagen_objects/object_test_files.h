// Writes small object folders (mobility.urdf + OBJ) into a fresh temporary directory, for error-case tests.
#pragma once
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "datagen/objects/load_object.h"

namespace sfa::datagen::testing {

class TempObjectDir {
 public:
  TempObjectDir() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("sfa_objects_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_ / "textured_objs");
  }
  ~TempObjectDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }
  void write(const std::string& relative, const std::string& text) const {
    std::ofstream(path_ / relative) << text;
  }

 private:
  std::filesystem::path path_;
};

// A unit cube OBJ (8 vertices, 12 triangles) spanning [x0, x0+sx] x [0, sy] x [0, sz].
inline std::string box_obj(double x0, double sx, double sy, double sz, double y0 = 0, double z0 = 0) {
  std::string s;
  for (int i = 0; i < 8; ++i)
    s += "v " + std::to_string(x0 + (i & 1 ? sx : 0)) + " " + std::to_string(y0 + (i & 2 ? sy : 0)) + " " +
         std::to_string(z0 + (i & 4 ? sz : 0)) + "\n";
  s += "f 1 3 2\nf 2 3 4\nf 5 6 7\nf 6 8 7\nf 1 2 5\nf 2 6 5\nf 3 7 4\nf 4 7 8\nf 1 5 3\nf 3 5 7\nf 2 4 6\nf 4 8 6\n";
  return s;
}

// URDF with a root link "base" carrying `base_mesh`, and one joint `joint_xml` (a full <joint> element) to link
// "part" carrying `part_mesh`.
inline std::string one_joint_urdf(const std::string& base_mesh, const std::string& part_mesh,
                                  const std::string& joint_xml) {
  return "<?xml version=\"1.0\"?>\n<robot name=\"t\">\n"
         "  <link name=\"base\"><visual><geometry><mesh filename=\"" + base_mesh + "\"/></geometry></visual></link>\n"
         "  <link name=\"part\"><visual><geometry><mesh filename=\"" + part_mesh + "\"/></geometry></visual>\n"
         "    <collision><geometry><mesh filename=\"" + part_mesh + "\"/></geometry></collision></link>\n" +
         joint_xml + "\n</robot>\n";
}

inline const char* kRevoluteJointXml =
    "  <joint name=\"hinge\" type=\"revolute\"><origin xyz=\"0 0 0\"/><axis xyz=\"0 0 1\"/>"
    "<parent link=\"base\"/><child link=\"part\"/><limit lower=\"0\" upper=\"1\"/></joint>";

// Runs load_object and returns the message of the runtime_error it must throw.
inline std::string load_error(const std::filesystem::path& dir) {
  try {
    load_object(dir);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "load_object(" << dir << ") did not throw";
  return "";
}

}  // namespace sfa::datagen::testing
