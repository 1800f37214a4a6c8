// The cases of issue 14 for object folders: crashes and hangs (deep nesting, huge files), paths that escape the
// folder, and inputs libraries read silently wrong (OBJ nan / inf / missing coordinates / bad indices, URDF NaN,
// scale 0, huge limits, a link with two parents). Each is one std::runtime_error naming the file.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <fstream>

#include "datagen/objects/load_object.h"
#include "object_test_files.h"

namespace sfa::datagen {
namespace {

using testing::box_obj;
using testing::load_error;
using testing::kRevoluteJointXml;
using testing::one_joint_urdf;
using testing::TempObjectDir;

#define EXPECT_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << (msg)

// A folder whose part mesh is `part_obj` (text) and whose URDF uses `joint_xml`.
void write_object(const TempObjectDir& d, const std::string& part_obj, const std::string& joint_xml = kRevoluteJointXml) {
  d.write("textured_objs/base.obj", box_obj(0, 1, 1, 1));
  d.write("textured_objs/part.obj", part_obj);
  d.write("mobility.urdf", one_joint_urdf("textured_objs/base.obj", "textured_objs/part.obj", joint_xml));
}

TEST(UntrustedUrdf, DeepNestingIsRefusedQuicklyBeforeParsing) {
  TempObjectDir d;
  write_object(d, box_obj(1, 0.1, 1, 1));
  std::string deep;
  for (int i = 0; i < 50000; ++i) deep += "<a>";
  for (int i = 0; i < 50000; ++i) deep += "</a>";
  d.write("mobility.urdf", "<robot name=\"t\"><link name=\"base\">" + deep + "</link></robot>");
  const auto start = std::chrono::steady_clock::now();
  const std::string msg = load_error(d.path());
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
  EXPECT_HAS(msg, "mobility.urdf");
  EXPECT_HAS(msg, "XML nesting deeper than 64 elements (line 1)");
}

TEST(UntrustedUrdf, OversizedFileIsRefused) {
  TempObjectDir d;
  write_object(d, box_obj(1, 0.1, 1, 1));
  std::ofstream(d.path() / "mobility.urdf") << "<robot name=\"t\"><!--" << std::string(9 << 20, 'x') << "--></robot>";
  EXPECT_HAS(load_error(d.path()), "URDF is 9437215 bytes, over the limit of 8388608");
}

TEST(UntrustedUrdf, MeshPathsMustStayInsideTheObjectFolder) {
  TempObjectDir d;
  write_object(d, box_obj(1, 0.1, 1, 1));
  std::ofstream(d.path().parent_path() / (d.path().filename().string() + "_outside.obj")) << box_obj(0, 1, 1, 1);
  const std::string outside = "../" + d.path().filename().string() + "_outside.obj";
  d.write("mobility.urdf", one_joint_urdf("textured_objs/base.obj", outside, kRevoluteJointXml));
  std::string msg = load_error(d.path());
  EXPECT_HAS(msg, "link 'part' <visual> mesh '" + outside + "' resolves to");
  EXPECT_HAS(msg, "outside the object folder");
  EXPECT_HAS(msg, "SFA_MESH_DIRS");

  d.write("mobility.urdf", one_joint_urdf("../../../../../../etc/passwd", "textured_objs/part.obj", kRevoluteJointXml));
  EXPECT_HAS(load_error(d.path()), "resolves to /etc/passwd, outside the object folder");
  d.write("mobility.urdf", one_joint_urdf("file:///etc/passwd", "textured_objs/part.obj", kRevoluteJointXml));
  EXPECT_HAS(load_error(d.path()), "resolves to /etc/passwd, outside the object folder");

  // A symlink inside the folder that points out is resolved first.
  std::filesystem::create_symlink(d.path().parent_path() / (d.path().filename().string() + "_outside.obj"),
                                  d.path() / "textured_objs/link.obj");
  d.write("mobility.urdf", one_joint_urdf("textured_objs/base.obj", "textured_objs/link.obj", kRevoluteJointXml));
  EXPECT_HAS(load_error(d.path()), "outside the object folder");

  // ... unless the user allows the shared folder explicitly.
  ::setenv("SFA_MESH_DIRS", d.path().parent_path().c_str(), 1);
  EXPECT_EQ(load_object(d.path()).links.size(), 2u);
  ::unsetenv("SFA_MESH_DIRS");
  std::filesystem::remove(d.path().parent_path() / (d.path().filename().string() + "_outside.obj"));
}

TEST(UntrustedUrdf, MtlAndTexturePathsMustStayInsideTheObjectFolder) {
  TempObjectDir d;
  write_object(d, "mtllib ../../../../../../etc/hostname\n" + box_obj(1, 0.1, 1, 1));
  EXPECT_HAS(load_error(d.path()), "part.obj: mtllib '../../../../../../etc/hostname' resolves to");
  write_object(d, "mtllib part.mtl\nusemtl m\n" + box_obj(1, 0.1, 1, 1));
  d.write("textured_objs/part.mtl", "newmtl m\nKd 1 1 1\nmap_Kd ../../../../../../etc/passwd\n");
  const std::string msg = load_error(d.path());
  EXPECT_HAS(msg, "part.mtl: map_Kd texture '../../../../../../etc/passwd' resolves to /etc/passwd");
  d.write("textured_objs/part.mtl", "newmtl m\nKd nan 1 1\n");
  EXPECT_HAS(load_error(d.path()), "part.mtl: line 2: 'Kd': 'nan' is not a finite number");
}

TEST(UntrustedObj, NonFiniteAndMissingCoordinatesAreErrorsWithTheLine) {
  TempObjectDir d;
  write_object(d, box_obj(1, 0.1, 1, 1) + "v nan nan nan\n");
  EXPECT_HAS(load_error(d.path()), "part.obj: line 21: 'v': 'nan' is not a finite number");
  write_object(d, "v inf 0 0\n" + box_obj(1, 0.1, 1, 1));
  EXPECT_HAS(load_error(d.path()), "part.obj: line 1: 'v': 'inf' is not a finite number");
  write_object(d, "v 1e400 0 0\n" + box_obj(1, 0.1, 1, 1));
  EXPECT_HAS(load_error(d.path()), "'1e400' is not a finite number");
  write_object(d, "v 1\n" + box_obj(1, 0.1, 1, 1));
  EXPECT_HAS(load_error(d.path()), "part.obj: line 1: vertex has 1 numbers");
  write_object(d, "v 1e10 0 0\n" + box_obj(1, 0.1, 1, 1));
  EXPECT_HAS(load_error(d.path()), "out of range");
}

TEST(UntrustedObj, UnresolvableIndicesAreErrors) {
  TempObjectDir d;
  write_object(d, box_obj(1, 0.1, 1, 1) + "f 1 2 99999999999999999999\n");
  EXPECT_HAS(load_error(d.path()), "line 21: 'f' corner '99999999999999999999': vertex index");
  write_object(d, box_obj(1, 0.1, 1, 1) + "f 1 2 9\n");
  EXPECT_HAS(load_error(d.path()), "vertex index '9' does not refer to one of the 8 vertices of the file");
  write_object(d, box_obj(1, 0.1, 1, 1) + "vt 0 0\nf 1/1 2/2 3/1\n");
  EXPECT_HAS(load_error(d.path()), "texture coordinate index '2' does not refer to one of the 1 texture coordinates");
  write_object(d, box_obj(1, 0.1, 1, 1) + "f 1//1 2//1 3//1\n");
  EXPECT_HAS(load_error(d.path()), "normal index '1' does not refer to one of the 0 normals");
  write_object(d, box_obj(1, 0.1, 1, 1) + "f -9 -2 -1\n");
  EXPECT_HAS(load_error(d.path()), "vertex index '-9'");
  write_object(d, box_obj(1, 0.1, 1, 1) + "f 0 1 2\n");
  EXPECT_HAS(load_error(d.path()), "vertex index '0'");
  // Valid relative indices and full corners still load.
  write_object(d, box_obj(1, 0.1, 1, 1) + "vt 0 0\nvn 0 0 1\nf -3/1/1 -2/1/1 -1/-1/-1\n");
  EXPECT_EQ(load_object(d.path()).links[1].visual.faces.size(), 13u);
}

TEST(UntrustedUrdf, NonFiniteOriginAndScaleAreErrorsNotMissingMeshes) {
  TempObjectDir d;
  write_object(d, box_obj(1, 0.1, 1, 1));
  const auto urdf_with_visual = [&](const std::string& inner) {
    return "<robot name=\"t\"><link name=\"base\"><visual>" + inner + "</visual></link></robot>";
  };
  d.write("mobility.urdf",
          urdf_with_visual("<origin xyz=\"nan 0 0\"/><geometry><mesh filename=\"textured_objs/base.obj\"/></geometry>"));
  EXPECT_HAS(load_error(d.path()), "mobility.urdf: line 1: link 'base' <origin xyz=\"nan 0 0\">: 'nan' is not a finite number");
  d.write("mobility.urdf", urdf_with_visual("<geometry><mesh filename=\"textured_objs/base.obj\" scale=\"1 nan 1\"/></geometry>"));
  EXPECT_HAS(load_error(d.path()), "<mesh scale=\"1 nan 1\">: 'nan' is not a finite number");
  d.write("mobility.urdf", urdf_with_visual("<geometry><mesh filename=\"textured_objs/base.obj\" scale=\"1 0 1\"/></geometry>"));
  EXPECT_HAS(load_error(d.path()), "<mesh scale>: a scale of 0 collapses the mesh");
  d.write("mobility.urdf", urdf_with_visual("<geometry><mesh filename=\"textured_objs/base.obj\" scale=\"1 1\"/></geometry>"));
  EXPECT_HAS(load_error(d.path()), "2 numbers, expected 3");
  d.write("mobility.urdf", urdf_with_visual("<geometry><box size=\"1 -1 1\"/></geometry>"));
  EXPECT_HAS(load_error(d.path()), "<box size>: sizes must be positive");
}

TEST(UntrustedUrdf, HugeLimitsAreOutOfRange) {
  TempObjectDir d;
  write_object(d, box_obj(1, 0.1, 1, 1),
               "<joint name=\"hinge\" type=\"revolute\"><axis xyz=\"0 0 1\"/><parent link=\"base\"/>"
               "<child link=\"part\"/><limit lower=\"-1e300\" upper=\"1e300\"/></joint>");
  EXPECT_HAS(load_error(d.path()), "joint 'hinge' <limit lower=\"-1e300\">: -1e300 is out of range (|x| > 1000000");
}

TEST(UntrustedUrdf, ReversedLimitsAreSwappedWithAWarning) {
  TempObjectDir d;
  write_object(d, box_obj(1, 0.1, 1, 1),
               "<joint name=\"hinge\" type=\"revolute\"><axis xyz=\"0 0 1\"/><parent link=\"base\"/>"
               "<child link=\"part\"/><limit lower=\"1\" upper=\"-0.5\"/></joint>");
  ::testing::internal::CaptureStderr();
  const ArticulatedObject obj = load_object(d.path());
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_DOUBLE_EQ(obj.joints[0].lower, -0.5);
  EXPECT_DOUBLE_EQ(obj.joints[0].upper, 1.0);
  EXPECT_HAS(err, "sfa: warning: ");
  EXPECT_HAS(err, "mobility.urdf: joint 'hinge' has lower limit 1 > upper limit -0.5; using [-0.5, 1]");
}

TEST(UntrustedUrdf, ALinkWithTwoParentJointsIsRefused) {
  TempObjectDir d;
  write_object(d, box_obj(1, 0.1, 1, 1),
               std::string(kRevoluteJointXml) +
                   "<joint name=\"again\" type=\"fixed\"><parent link=\"base\"/><child link=\"part\"/></joint>");
  EXPECT_HAS(load_error(d.path()), "link 'part' is the child of two joints ('hinge' and 'again', line 6)");
}

TEST(UntrustedMeta, DeeplyNestedJsonIsAnErrorNotAStackOverflow) {
  TempObjectDir d;
  write_object(d, box_obj(1, 0.1, 1, 1));
  d.write("meta.json", "{\"x\": " + std::string(1000000, '[') + "}");
  EXPECT_HAS(load_error(d.path()), "meta.json: malformed JSON: nested deeper than 64 levels");
}

}  // namespace
}  // namespace sfa::datagen
