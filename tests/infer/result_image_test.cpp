// result.png: size from the layout, every panel drawn, the part colours, markers and joint axes present.
#include "infer/result_image.h"

#include <gtest/gtest.h>

#include <fstream>

#include "infer/part_color.h"
#include "tests/datagen_objects/object_test_files.h"
#include "tests/infer/test_meshes.h"

namespace sfa::infer {
namespace {

using testing::box_mesh;

// A two-part model: a box base and a door with a revolute joint, a drawer with a prismatic one.
ArticulatedModel two_joint_model() {
  ArticulatedModel m;
  m.object_id = "demo";
  m.parts.resize(3);
  m.parts[0] = {1, "base", box_mesh({-0.5f, -0.4f, -0.6f}, {0.5f, 0.4f, 0.6f}), false, {}};
  m.parts[1] = {2, "part_2", box_mesh({0.5f, -0.4f, 0.0f}, {0.55f, 0.4f, 0.6f}), true, {}};
  m.parts[1].joint.type = kRevolute;
  m.parts[1].joint.pivot = Eigen::Vector3d(0.55, -0.4, 0.3);
  m.parts[2] = {3, "part_3", box_mesh({0.2f, -0.35f, -0.55f}, {0.75f, 0.35f, -0.05f}), true, {}};
  m.parts[2].joint.type = kPrismatic;
  m.parts[2].joint.axis = Eigen::Vector3d::UnitX();
  return m;
}

// Points on the front face (x = 0.5) of the base box: the upper half labelled `upper`, the rest base.
ResultPanelStep front_face_step(int upper, const std::string& title) {
  ResultPanelStep s;
  for (int a = 0; a < 40; ++a)
    for (int b = 0; b < 60; ++b) {
      const float y = -0.4f + 0.8f * a / 39, z = -0.6f + 1.2f * b / 59;
      s.points.insert(s.points.end(), {0.5f, y, z, 1, 0, 0, 0.5f, 0.5f, 0.5f});
      s.labels.push_back(z > 0 ? upper : 1);
    }
  s.hold_point = Eigen::Vector3f(0.5f, 0.0f, -0.3f);
  s.push_point = Eigen::Vector3f(0.5f, 0.3f, 0.3f);
  s.push_direction = Eigen::Vector3f(-1, 0, 0);
  s.title = title;
  return s;
}

// Pixels of panel p's picture (below the title, above the legend) for which `pred` holds.
template <class Pred>
int count_in_panel(const core::Image& img, const ResultLayout& layout, int p, Pred pred) {
  const Eigen::Vector2i o = layout.panel_origin(p);
  int n = 0;
  for (int v = 0; v < layout.panel_size; ++v)
    for (int u = 0; u < layout.panel_size; ++u) n += pred(img.colour(o.x() + u, o.y() + layout.title_height + v));
  return n;
}

bool is(const Eigen::Vector3f& a, const Eigen::Vector3f& b) { return (a - b).cwiseAbs().maxCoeff() < 1.5f / 255; }

TEST(ResultImage, OnePanelPerStepPlusTheModel) {
  const std::vector<ResultPanelStep> steps = {front_face_step(1, "step 1: nothing moved"),
                                              front_face_step(2, "step 2: part 2 moved"),
                                              front_face_step(2, "step 3")};
  const ArticulatedModel model = two_joint_model();
  const core::Image img = render_result_image(steps, model);
  const ResultLayout layout = result_layout(3);
  ASSERT_EQ(layout.panels, 4);
  ASSERT_EQ(layout.columns, 3);
  ASSERT_EQ(layout.rows, 2);
  EXPECT_EQ(img.width, 3 * 360 + 4 * 6);
  EXPECT_EQ(img.height, 2 * (30 + 360 + 40) + 3 * 6);

  const Eigen::Vector3f white(1, 1, 1);
  for (int p = 0; p < 4; ++p)
    EXPECT_GT(count_in_panel(img, layout, p, [&](const Eigen::Vector3f& c) { return !is(c, white); }), 2000) << p;
  // Step 1 shows only the base colour, step 2 the discovered part too (shaded: same hue, scaled).
  auto shade_of = [](const Eigen::Vector3f& colour) {
    return [colour](const Eigen::Vector3f& c) {
      const float k = c.norm() / colour.norm();
      return k > 0.3f && (c - k * colour).cwiseAbs().maxCoeff() < 0.03f;
    };
  };
  EXPECT_EQ(count_in_panel(img, layout, 0, shade_of(part_color(2))), 0);
  EXPECT_GT(count_in_panel(img, layout, 1, shade_of(part_color(2))), 1000);
  EXPECT_GT(count_in_panel(img, layout, 1, shade_of(part_color(1))), 1000);
  // Hold marker (black rings: the cloud has no black) and push arrow (orange) in every step panel.
  for (int p = 0; p < 3; ++p) {
    EXPECT_GT(count_in_panel(img, layout, p, [](const Eigen::Vector3f& c) { return is(c, {0, 0, 0}); }), 100);
    EXPECT_GT(count_in_panel(img, layout, p, [](const Eigen::Vector3f& c) { return is(c, {1.0f, 0.45f, 0.0f}); }), 30);
  }
  // The model panel: all three part colours and both axis colours.
  for (int label = 1; label <= 3; ++label)
    EXPECT_GT(count_in_panel(img, layout, 3, shade_of(part_color(label))), 300) << label;
  EXPECT_GT(count_in_panel(img, layout, 3, [](const Eigen::Vector3f& c) { return is(c, {0.85f, 0.1f, 0.65f}); }), 100);
  EXPECT_GT(count_in_panel(img, layout, 3, [](const Eigen::Vector3f& c) { return is(c, {0.1f, 0.35f, 0.95f}); }), 100);
}

TEST(ResultImage, WritesAPngOfTheLayoutSize) {
  datagen::testing::TempObjectDir dir;
  const std::filesystem::path file = dir.path() / "result.png";
  write_result_png(file, {front_face_step(2, "step 1")}, two_joint_model());
  std::ifstream in(file, std::ios::binary);
  unsigned char header[24] = {};
  in.read(reinterpret_cast<char*>(header), sizeof header);
  ASSERT_TRUE(in);
  EXPECT_EQ(header[1], 'P');
  EXPECT_EQ(header[2], 'N');
  EXPECT_EQ(header[3], 'G');
  auto be32 = [&](int at) { return (header[at] << 24) | (header[at + 1] << 16) | (header[at + 2] << 8) | header[at + 3]; };
  const ResultLayout layout = result_layout(1);
  EXPECT_EQ(be32(16), layout.width());   // IHDR width
  EXPECT_EQ(be32(20), layout.height());  // IHDR height
  EXPECT_EQ(layout.width(), 2 * 360 + 3 * 6);
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));
}

TEST(ResultImage, MismatchedPointsAndLabelsAreAnError) {
  ResultPanelStep bad = front_face_step(1, "bad");
  bad.labels.pop_back();
  EXPECT_THROW(render_result_image({bad}, two_joint_model()), std::invalid_argument);
}

}  // namespace
}  // namespace sfa::infer
