// Rasteriser: analytic depth of a known box, link-id and colour images, normals, near clipping, determinism.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "datagen/render/camera_rig.h"
#include "datagen/render/depth_noise.h"
#include "datagen/render/rasterizer.h"
#include "tests/datagen_render/test_helpers.h"

using namespace sfa::datagen;
using sfa::testing::box_soup;

namespace {

// Entry distance t of ray o + t d into the box [lo, hi] (slab method); false when it misses.
bool ray_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
             double& t_enter) {
  double t0 = -1e30, t1 = 1e30;
  for (int a = 0; a < 3; ++a) {
    const double inv = 1.0 / d[a];
    double ta = (lo[a] - o[a]) * inv, tb = (hi[a] - o[a]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  t_enter = t0;
  return t0 <= t1 && t0 > 0;
}

}  // namespace

TEST(Rasterizer, FrontalBoxDepthIsTheFaceDistance) {
  // Camera on +X at distance 3 looking at the origin; the box face x = 0.5 is at depth exactly 2.5.
  const Camera cam = look_at({3, 0, 0}, {0, 0, 0}, CameraIntrinsics::from_fov(64, 64, 60));
  const RenderedView view = render_view(box_soup({-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f}), cam);
  // The face spans +-0.5 around the image centre at depth 2.5: +-0.5 * fx / 2.5 pixels.
  const double half_px = 0.5 * cam.intrinsics.fx / 2.5;
  int hits = 0;
  for (int v = 0; v < 64; ++v)
    for (int u = 0; u < 64; ++u) {
      const double du = std::abs(u + 0.5 - 32), dv = std::abs(v + 0.5 - 32);
      if (du < half_px - 0.01 && dv < half_px - 0.01) {
        ASSERT_TRUE(view.hit(u, v)) << u << "," << v;
        EXPECT_NEAR(view.depth[view.index(u, v)], 2.5, 1e-5);
        EXPECT_TRUE(view.normal[view.index(u, v)].isApprox(Eigen::Vector3f::UnitX(), 1e-6f));
        ++hits;
      } else if (du > half_px + 0.01 || dv > half_px + 0.01) {
        EXPECT_FALSE(view.hit(u, v)) << u << "," << v;
        EXPECT_EQ(view.depth[view.index(u, v)], 0.0f);
        EXPECT_EQ(view.link[view.index(u, v)], -1);
      }
    }
  EXPECT_GT(hits, 100);
}

TEST(Rasterizer, ObliqueBoxDepthMatchesRayCast) {
  const Eigen::Vector3d lo(-0.4, -0.6, -0.3), hi(0.5, 0.3, 0.7);
  const Camera cam = look_at({2.5, 1.7, 1.9}, {0.1, -0.1, 0.2}, CameraIntrinsics::from_fov(96, 80, 50));
  const RenderedView view = render_view(box_soup(lo.cast<float>(), hi.cast<float>()), cam);
  const Eigen::Vector3d eye = cam.position();
  int checked = 0;
  for (int v = 0; v < view.height; ++v)
    for (int u = 0; u < view.width; ++u) {
      const Eigen::Vector3d dir = cam.unproject(u + 0.5, v + 0.5, 1.0) - eye;  // reaches depth 1
      double t_in, t_grown, t_shrunk;
      const bool hits_grown = ray_box(eye, dir, lo.array() - 1e-3, hi.array() + 1e-3, t_grown);
      const bool hits_shrunk = ray_box(eye, dir, lo.array() + 1e-3, hi.array() - 1e-3, t_shrunk);
      if (!hits_grown) {
        EXPECT_FALSE(view.hit(u, v)) << u << "," << v;
        continue;
      }
      if (!hits_shrunk) continue;  // within 1e-3 of a silhouette edge: either answer is right
      ASSERT_TRUE(view.hit(u, v)) << u << "," << v;
      ASSERT_TRUE(ray_box(eye, dir, lo, hi, t_in));
      EXPECT_NEAR(view.depth[view.index(u, v)], t_in, 2e-5 * t_in) << u << "," << v;  // depth = t because dir.z = 1
      ++checked;
    }
  EXPECT_GT(checked, 500);
}

TEST(Rasterizer, LinkIdImageLabelsEachPart) {
  // Three boxes side by side along Y, links 0, 1 and 4, different colours, seen from +X.
  TriangleSoup soup;
  const Eigen::Vector3f colours[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int links[3] = {0, 1, 4};
  for (int b = 0; b < 3; ++b) {
    const float y0 = -0.9f + 0.65f * b;
    soup.append(sfa::testing::box_mesh({-0.3f, y0, -0.3f}, {0.3f, y0 + 0.5f, 0.3f}, colours[b]),
                Eigen::Isometry3d::Identity(), links[b]);
  }
  const Camera cam = look_at({3, 0, 0}, {0, 0, 0}, CameraIntrinsics::from_fov(128, 128, 60));
  const RenderedView view = render_view(soup, cam);
  int counts[5] = {0, 0, 0, 0, 0};
  for (size_t p = 0; p < view.link.size(); ++p) {
    if (view.link[p] < 0) continue;
    ASSERT_TRUE(view.link[p] == 0 || view.link[p] == 1 || view.link[p] == 4);
    ++counts[view.link[p]];
  }
  EXPECT_GT(counts[0], 200);
  EXPECT_GT(counts[1], 200);
  EXPECT_GT(counts[4], 200);
  for (int b = 0; b < 3; ++b) {
    // Centre of each box's front face, projected: that pixel shows that box's link and colour.
    const Eigen::Vector3d centre(0.3, -0.9 + 0.65 * b + 0.25, 0.0);
    const Eigen::Vector3d uvz = cam.project(centre);
    const int u = static_cast<int>(uvz.x()), v = static_cast<int>(uvz.y());
    EXPECT_EQ(view.link[view.index(u, v)], links[b]);
    EXPECT_TRUE(view.rgb[view.index(u, v)].isApprox(colours[b]));
    EXPECT_NEAR(view.depth[view.index(u, v)], 2.7, 1e-5);
  }
  // Looking along -X with Z up, world +Y is image right (not mirrored): box 0 (most negative Y) is on the left.
  EXPECT_LT(cam.project({0.3, -0.65, 0}).x(), cam.project({0.3, 0.65, 0}).x());
}

TEST(Rasterizer, NearerPartOccludesFartherOne) {
  TriangleSoup soup;
  soup.append(sfa::testing::box_mesh({-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f}, {1, 1, 1}),
              Eigen::Isometry3d::Identity(), 0);
  soup.append(sfa::testing::box_mesh({0.6f, -0.1f, -0.1f}, {0.8f, 0.1f, 0.1f}, {1, 0, 0}),
              Eigen::Isometry3d::Identity(), 2);
  const Camera cam = look_at({3, 0, 0}, {0, 0, 0}, CameraIntrinsics::from_fov(64, 64, 60));
  const RenderedView view = render_view(soup, cam);
  EXPECT_EQ(view.link[view.index(32, 32)], 2);
  EXPECT_NEAR(view.depth[view.index(32, 32)], 2.2, 1e-5);
  EXPECT_EQ(view.link[view.index(32, 26)], 0);  // off the small box, on the big one
}

TEST(Rasterizer, GeometryBehindTheNearPlaneIsClipped) {
  // Camera inside a big box: only the walls in front (depth >= near) are drawn, at their true depth.
  const Camera cam = look_at({0, 0, 0.1}, {1, 0, 0.1}, CameraIntrinsics::from_fov(32, 32, 90));
  const RenderedView view = render_view(box_soup({-2, -2, -2}, {2, 2, 2}), cam);
  EXPECT_TRUE(view.hit(16, 16));
  EXPECT_NEAR(view.depth[view.index(16, 16)], 2.0, 1e-5);
  for (float d : view.depth) EXPECT_GE(d, 0.0f);
  for (int p = 0; p < 32 * 32; ++p) EXPECT_GE(view.face[p], 0);  // walls everywhere, no holes
}

TEST(Rasterizer, SameImagesForAnyThreadCount) {
  const TriangleSoup soup = box_soup({-0.5f, -0.7f, -0.2f}, {0.6f, 0.4f, 0.9f});
  const std::vector<Camera> cams = make_camera_rig(CameraRigConfig{}, 7);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = render_views(soup, cams);
  omp_set_num_threads(2);
  const auto two = render_views(soup, cams);
  omp_set_num_threads(saved);
  ASSERT_EQ(one.size(), 4u);
  for (size_t c = 0; c < one.size(); ++c) {
    EXPECT_EQ(one[c].depth, two[c].depth);
    EXPECT_EQ(one[c].face, two[c].face);
  }
}

TEST(Rasterizer, RejectsInvalidSoup) {
  TriangleSoup soup = box_soup({0, 0, 0}, {1, 1, 1});
  soup.faces[3] = {0, 1, 99};
  const Camera cam = look_at({3, 0, 0}, {0, 0, 0}, CameraIntrinsics::from_fov(8, 8, 60));
  try {
    render_view(soup, cam);
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("face 3"), std::string::npos) << e.what();
  }
  TriangleSoup nan_soup = box_soup({0, 0, 0}, {1, 1, 1});
  nan_soup.vertices[2].x() = NAN;
  EXPECT_THROW(render_view(nan_soup, cam), std::invalid_argument);
}

TEST(DepthNoise, SeededGaussianWithDepthDependentSigma) {
  const Camera cam = look_at({3, 0, 0}, {0, 0, 0}, CameraIntrinsics::from_fov(128, 128, 30));
  const RenderedView clean = render_view(box_soup({-2, -2, -2}, {0.5f, 2, 2}), cam);  // fills the image at 2.5
  DepthNoiseConfig noise;
  noise.sigma_base = 0.001;
  noise.sigma_per_depth2 = 0.002;  // sigma = 0.001 + 0.002 * 6.25 = 0.0135
  RenderedView a = clean, b = clean, c = clean;
  add_depth_noise(a, noise, 5);
  add_depth_noise(b, noise, 5);
  add_depth_noise(c, noise, 6);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_NE(a.depth, c.depth);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (size_t p = 0; p < a.depth.size(); ++p) {
    ASSERT_TRUE(clean.face[p] >= 0);
    const double e = a.depth[p] - clean.depth[p];
    sum += e;
    sum2 += e * e;
    ++n;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.0005);
  EXPECT_NEAR(sd, 0.0135, 0.0135 * 0.03);
}
