// Bad object folders give one std::runtime_error whose message names the offending file and the problem.
#include <gtest/gtest.h>

#include "datagen/objects/load_object.h"
#include "object_test_files.h"

namespace sfa::datagen {
namespace {

using testing::box_obj;
using testing::load_error;
using testing::kRevoluteJointXml;
using testing::one_joint_urdf;
using testing::TempObjectDir;

void write_valid_meshes(const TempObjectDir& d) {
  d.write("textured_objs/base.obj", box_obj(0, 1, 1, 1));
  d.write("textured_objs/part.obj", box_obj(1, 0.1, 1, 1));
}

TEST(LoadErrors, ValidBaselineLoads) {
  TempObjectDir d;
  write_valid_meshes(d);
  d.write("mobility.urdf", one_joint_urdf("textured_objs/base.obj", "textured_objs/part.obj", kRevoluteJointXml));
  const ArticulatedObject obj = load_object(d.path());
  EXPECT_EQ(obj.links.size(), 2u);
  EXPECT_EQ(obj.category, "");  // no meta.json
}

TEST(LoadErrors, MalformedXmlNamesTheUrdf) {
  TempObjectDir d;
  write_valid_meshes(d);
  d.write("mobility.urdf", "<?xml version=\"1.0\"?>\n<robot name=\"t\">\n  <link name=\"base\">\n</robot>\n");
  const std::string msg = load_error(d.path());
  EXPECT_NE(msg.find((d.path() / "mobility.urdf").string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("malformed XML"), std::string::npos) << msg;
}

TEST(LoadErrors, MissingMeshNamesUrdfAndMesh) {
  TempObjectDir d;
  write_valid_meshes(d);
  d.write("mobility.urdf", one_joint_urdf("textured_objs/base.obj", "textured_objs/nope.obj", kRevoluteJointXml));
  const std::string msg = load_error(d.path());
  EXPECT_NE(msg.find((d.path() / "mobility.urdf").string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("textured_objs/nope.obj"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not found"), std::string::npos) << msg;
}

TEST(LoadErrors, MovableJointWithoutAxisNamesUrdfAndJoint) {
  TempObjectDir d;
  write_valid_meshes(d);
  d.write("mobility.urdf",
          one_joint_urdf("textured_objs/base.obj", "textured_objs/part.obj",
                         "<joint name=\"slide_no_axis\" type=\"prismatic\"><parent link=\"base\"/>"
                         "<child link=\"part\"/><limit lower=\"0\" upper=\"1\"/></joint>"));
  const std::string msg = load_error(d.path());
  EXPECT_NE(msg.find((d.path() / "mobility.urdf").string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("slide_no_axis"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no <axis"), std::string::npos) << msg;
}

TEST(LoadErrors, ZeroSizeMeshNamesTheObj) {
  TempObjectDir d;
  write_valid_meshes(d);
  d.write("textured_objs/point.obj", "v 0.5 0.5 0.5\nv 0.5 0.5 0.5\nv 0.5 0.5 0.5\nf 1 2 3\n");
  d.write("mobility.urdf", one_joint_urdf("textured_objs/base.obj", "textured_objs/point.obj", kRevoluteJointXml));
  const std::string msg = load_error(d.path());
  EXPECT_NE(msg.find((d.path() / "textured_objs/point.obj").string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("zero size"), std::string::npos) << msg;
}

TEST(LoadErrors, MeshWithoutFacesNamesTheObj) {
  TempObjectDir d;
  write_valid_meshes(d);
  d.write("textured_objs/empty.obj", "# nothing\nv 0 0 0\nv 1 0 0\n");
  d.write("mobility.urdf", one_joint_urdf("textured_objs/base.obj", "textured_objs/empty.obj", kRevoluteJointXml));
  const std::string msg = load_error(d.path());
  EXPECT_NE(msg.find((d.path() / "textured_objs/empty.obj").string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("no faces"), std::string::npos) << msg;
}

TEST(LoadErrors, MissingUrdfNamesTheFolder) {
  TempObjectDir d;
  const std::string msg = load_error(d.path());
  EXPECT_NE(msg.find(d.path().string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("no mobility.urdf"), std::string::npos) << msg;
  EXPECT_NE(load_error(d.path() / "does_not_exist").find("object folder not found"), std::string::npos);
}

TEST(LoadErrors, UrdfdomSemanticErrorNamesTheUrdf) {
  TempObjectDir d;
  write_valid_meshes(d);
  d.write("mobility.urdf",
          one_joint_urdf("textured_objs/base.obj", "textured_objs/part.obj",
                         "<joint name=\"j\" type=\"revolute\"><axis xyz=\"0 0 1\"/><parent link=\"base\"/>"
                         "<child link=\"ghost\"/><limit lower=\"0\" upper=\"1\"/></joint>"));
  const std::string msg = load_error(d.path());
  EXPECT_NE(msg.find((d.path() / "mobility.urdf").string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("invalid URDF"), std::string::npos) << msg;
}

TEST(LoadErrors, NonFiniteJointOriginNamesUrdfAndJoint) {
  TempObjectDir d;
  write_valid_meshes(d);
  d.write("mobility.urdf",
          one_joint_urdf("textured_objs/base.obj", "textured_objs/part.obj",
                         "<joint name=\"bad_origin\" type=\"revolute\"><origin xyz=\"nan 0 0\"/><axis xyz=\"0 0 1\"/>"
                         "<parent link=\"base\"/><child link=\"part\"/><limit lower=\"0\" upper=\"1\"/></joint>"));
  const std::string msg = load_error(d.path());
  EXPECT_NE(msg.find((d.path() / "mobility.urdf").string()), std::string::npos) << msg;
  EXPECT_TRUE(msg.find("bad_origin") != std::string::npos || msg.find("invalid URDF") != std::string::npos) << msg;
}

TEST(LoadErrors, MalformedMetaJsonNamesTheFile) {
  TempObjectDir d;
  write_valid_meshes(d);
  d.write("mobility.urdf", one_joint_urdf("textured_objs/base.obj", "textured_objs/part.obj", kRevoluteJointXml));
  d.write("meta.json", "{\"model_cat\": \"Box\", ");
  const std::string msg = load_error(d.path());
  EXPECT_NE(msg.find((d.path() / "meta.json").string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("malformed JSON"), std::string::npos) << msg;
}

TEST(LoadErrors, MissingTextureNamesTheImage) {
  TempObjectDir d;
  write_valid_meshes(d);
  d.write("textured_objs/tex.mtl", "newmtl m\nKd 1 1 1\nmap_Kd ../images/missing.png\n");
  d.write("textured_objs/tex.obj", "mtllib tex.mtl\n" + box_obj(1, 0.1, 1, 1).replace(0, 0, "usemtl m\n"));
  d.write("mobility.urdf", one_joint_urdf("textured_objs/base.obj", "textured_objs/tex.obj", kRevoluteJointXml));
  const std::string msg = load_error(d.path());
  EXPECT_NE(msg.find("missing.png"), std::string::npos) << msg;
  EXPECT_NE(msg.find("texture image not found"), std::string::npos) << msg;
}

}  // namespace
}  // namespace sfa::datagen
