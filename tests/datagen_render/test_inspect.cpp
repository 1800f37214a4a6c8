// `sfa inspect`: the picture's layout and colours on a hand-made object, the command end to end, and rendering /
// observing the real PartNet-Mobility objects (skipped when ../shared/partnet-mobility is absent).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "datagen/objects/kinematics.h"
#include "datagen/objects/load_object.h"
#include "datagen/observe/inspect_image.h"
#include "datagen/observe/observation.h"
#include "datagen/render/camera_rig.h"
#include "datagen/render/link_color.h"
#include "datagen/render/rasterizer.h"
#include "datagen/render/triangle_soup.h"
#include "tests/datagen_render/test_helpers.h"

using namespace sfa::datagen;
namespace fs = std::filesystem;

namespace {
// Pixels of `tile` (x0, y0, size) whose colour is within 2/255 of `colour` times some shade in (0, 1].
int pixels_of_hue(const sfa::core::Image& image, int x0, int y0, int size, const Eigen::Vector3f& colour) {
  int n = 0;
  for (int v = y0; v < y0 + size; ++v)
    for (int u = x0; u < x0 + size; ++u) {
      const Eigen::Vector3f c = image.colour(u, v);
      const float shade = c.dot(colour) / colour.squaredNorm();
      if (shade > 0.3f && shade <= 1.01f && (c - shade * colour).norm() < 0.02f) ++n;
    }
  return n;
}
}  // namespace

TEST(Inspect, OpeningStateGoesFromRestToTheFartherLimit) {
  ArticulatedObject obj = sfa::testing::box_with_lid();
  EXPECT_EQ(opening_state(obj, 0.0)[1], 0.0);
  EXPECT_NEAR(opening_state(obj, 0.5)[1], M_PI / 4, 1e-12);
  EXPECT_NEAR(opening_state(obj, 1.0)[1], M_PI / 2, 1e-12);
  obj.joints[1].lower = -1.0;  // negative range (as 10495's scissors): open is the limit farther from rest
  obj.joints[1].upper = 0.0;
  EXPECT_NEAR(opening_state(obj, 1.0)[1], -1.0, 1e-12);
}

TEST(Inspect, GridShowsThreeStatesAndTheCloudByLink) {
  const ArticulatedObject obj = sfa::testing::box_with_lid();
  const int size = 64, gap = 2;
  const InspectImage picture = make_inspect_image(obj, size);
  ASSERT_EQ(picture.image.width, 3 * size + 2 * gap);
  ASSERT_EQ(picture.image.height, 3 * size + 2 * gap);
  ASSERT_EQ(picture.states.size(), 3u);
  EXPECT_EQ(picture.states[0].name, "closed");
  EXPECT_NEAR(picture.states[2].q[1], M_PI / 2, 1e-12);
  for (const InspectState& s : picture.states) {
    EXPECT_EQ(s.link_pixels[0], 0);  // the geometry-less root
    EXPECT_GT(s.link_pixels[1], 100);
    EXPECT_GT(s.link_pixels[2], 100);
  }
  // Cloud column: the box (fixed to the root) in the base grey, the lid in the first part colour.
  for (int row = 0; row < 3; ++row) {
    const int x0 = 2 * (size + gap), y0 = row * (size + gap);
    EXPECT_GT(pixels_of_hue(picture.image, x0, y0, size, link_color(0)), 100) << row;
    EXPECT_GT(pixels_of_hue(picture.image, x0, y0, size, link_color(1)), 20) << row;
  }
  // RGB column: the lid's orange shows in every state, and the picture changes as the lid opens.
  const Eigen::Vector3f lid_display = (0.12f + 0.88f * Eigen::Array3f(0.9f, 0.6f, 0.1f)).matrix();
  int changed = 0;
  for (int v = 0; v < size; ++v)
    for (int u = 0; u < size; ++u) changed += picture.image.get(u, v) != picture.image.get(u, 2 * (size + gap) + v);
  EXPECT_GT(changed, 50);
  EXPECT_GT(pixels_of_hue(picture.image, 0, 0, size, lid_display), 20);
  EXPECT_THROW(make_inspect_image(obj, 8), std::invalid_argument);
}

TEST(Inspect, CommandWritesAPngAndFailsClearlyOnAMissingFolder) {
  const fs::path object = fs::path(SFA_SHARED_DIR) / "partnet-mobility" / "7236";
  const fs::path out = fs::temp_directory_path() / "sfa_test_inspect.png";
  fs::remove(out);
  if (fs::exists(object)) {
    const std::string cmd = std::string(SFA_BINARY) + " inspect " + object.string() + " --out " + out.string() +
                            " --size 48 > /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::ifstream png(out, std::ios::binary);
    char signature[8] = {};
    png.read(signature, 8);
    EXPECT_EQ(std::string(signature + 1, 3), "PNG");
    EXPECT_GT(fs::file_size(out), 1000u);
    fs::remove(out);
  }
  const std::string bad = std::string(SFA_BINARY) + " inspect /nonexistent/object_dir --out " + out.string() +
                          " 2> " + out.string() + ".err";
  EXPECT_NE(std::system(bad.c_str()), 0);
  std::ifstream err(out.string() + ".err");
  const std::string message((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(message.find("/nonexistent/object_dir"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(out));
  fs::remove(out.string() + ".err");
}

TEST(RealObjects, EveryVisibleLinkIsRenderedAndObserved) {
  const fs::path root = fs::path(SFA_SHARED_DIR) / "partnet-mobility";
  if (!fs::exists(root)) GTEST_SKIP() << "no PartNet-Mobility samples at " << root;
  const std::vector<Camera> cameras = make_camera_rig(CameraRigConfig{}, 3);
  for (const char* id : {"7236", "40147", "10495", "100032", "179"}) {
    if (!fs::exists(root / id)) continue;
    const ArticulatedObject obj = load_object(root / id);
    for (double t : {0.0, 1.0}) {
      const std::vector<RenderedView> views = render_views(posed_soup(obj, opening_state(obj, t)), cameras);
      std::vector<long> pixels(obj.links.size(), 0);
      for (const RenderedView& view : views)
        for (int32_t link : view.link)
          if (link >= 0) ++pixels.at(link);
      const Observation obs = make_observation(views, cameras, ObservationConfig{}, 1);
      std::set<int> observed(obs.link.begin(), obs.link.end());
      for (size_t l = 0; l < obj.links.size(); ++l) {
        if (obj.links[l].visual.faces.empty()) continue;
        EXPECT_GT(pixels[l], 0) << id << " link " << obj.links[l].name << " t=" << t;
      }
      for (int i = 0; i < obs.num_points; ++i) {
        const float* row = obs.points.data() + i * kPointChannels;
        using Row = Eigen::Matrix<float, 9, 1>;
        ASSERT_TRUE(Eigen::Map<const Row>(row).allFinite()) << id;
        // Real objects fit [-1,1]^3 at rest; fully open parts (40147's drawer) may leave the [-1.5,1.5]^3 voxel
        // grid, whose voxelisation then drops them, but nothing flies away.
        for (int a = 0; a < 3; ++a) ASSERT_LE(std::abs(row[a]), t == 0.0 ? 1.0f + 1e-3f : 2.5f) << id;
        for (int a = 6; a < 9; ++a) ASSERT_TRUE(row[a] >= 0 && row[a] <= 1) << id;
      }
      EXPECT_GE(observed.size(), 2u) << id << ": the base and at least one moving part carry points";
    }
  }
}
