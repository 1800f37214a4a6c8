// Unit tests of the generator's building blocks: convex pieces (its random numbers: tests/core/test_random.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include "datagen/procedural/fit.h"
#include "datagen/procedural/geometry.h"

namespace sfa::datagen::procedural {
namespace {

// Signed volume by the divergence theorem: positive iff every face is wound counter-clockwise from outside.
double signed_volume(const Piece& p) {
  double v = 0;
  for (const auto& f : p.faces)
    v += p.vertices[f[0]].dot(p.vertices[f[1]].cross(p.vertices[f[2]])) / 6.0;
  return v;
}
double total_volume(const std::vector<Piece>& pieces) {
  double v = 0;
  for (const Piece& p : pieces) v += signed_volume(p);
  return v;
}

TEST(ProceduralGeometry, BoxIsClosedOutwardAndHasItsVolume) {
  const Mat3 r = rotation_about(Vec3(1, 2, 3), 0.7);
  const Piece b = box_piece({0.1, -0.2, 0.3}, {0.2, 0.5, 1.0}, 0, r);
  EXPECT_EQ(b.vertices.size(), 8u);
  EXPECT_EQ(b.faces.size(), 12u);
  EXPECT_NEAR(signed_volume(b), 0.2 * 0.5 * 1.0, 1e-12);
}

TEST(ProceduralGeometry, PrismHasTheRegularPolygonArea) {
  const int n = 12;
  const double r = 0.3, len = 0.4;
  const Piece p = prism_piece({1, 0, 0}, Vec3(0, 1, 1), r, len, n, 0);
  EXPECT_EQ(p.faces.size(), (size_t)(2 * (n - 2) + 2 * n));
  EXPECT_NEAR(signed_volume(p), 0.5 * n * r * r * std::sin(2 * M_PI / n) * len, 1e-12);
  // Axis-aligned prisms put a corner on +x, so a z prism's extent along x is exactly the circumradius.
  const Piece z = prism_piece({0, 0, 0}, Vec3::UnitZ(), r, len, n, 0);
  double max_x = -1;
  for (const Vec3& v : z.vertices) max_x = std::max(max_x, v.x());
  EXPECT_NEAR(max_x, r, 1e-12);
}

TEST(ProceduralGeometry, OpenBoxSlabsLineTheWallsWithoutOverlap) {
  std::vector<Piece> slabs;
  const Vec3 lo(0, 0, 0), hi(1.0, 0.8, 0.6);
  const double t = 0.05;
  add_open_box(slabs, lo, hi, t, Face::PosX, 0);
  ASSERT_EQ(slabs.size(), 5u);
  // Outer volume minus the empty inside (open at +x, so the inside reaches x = 1).
  const double expected = 1.0 * 0.8 * 0.6 - (1.0 - t) * (0.8 - 2 * t) * (0.6 - 2 * t);
  EXPECT_NEAR(total_volume(slabs), expected, 1e-12);
}

TEST(ProceduralGeometry, RingWallIsTangentToItsRadius) {
  std::vector<Piece> ring;
  add_ring_wall(ring, {0, 0, 0}, 0.5, 0.05, 0.2, 12, 0);
  ASSERT_EQ(ring.size(), 12u);
  for (const Piece& p : ring) {
    double rmin = 1e9;
    for (const Vec3& v : p.vertices) rmin = std::min(rmin, std::hypot(v.x(), v.y()));
    // Inner face at distance 0.45 from the axis; its corners are a bit farther.
    EXPECT_GT(rmin, 0.45 - 1e-9);
    EXPECT_LT(rmin, 0.45 / std::cos(M_PI / 12) + 0.05);
  }
}

TEST(ProceduralFit, RevoluteRangeShrinksToTheBoxAnalytically) {
  // A rod of length 1 from the pivot (0, -0.6, 0) along +y, rotating about z: its tip is at x = -sin q (plus
  // 1e-4 cos q for the rod's half thickness). Inside reach 0.8 that allows sin q <= 0.8, q <= asin(0.8) = 0.9273;
  // sampled in steps of 0.02 the last safe sample is 0.92 (sin 0.92 = 0.7956, sin 0.94 = 0.8076).
  Blueprint bp;
  bp.category = "Test";
  bp.links.resize(2);
  bp.links[0].pieces.push_back(slab({-0.1, -0.1, -0.1}, {0.1, 0.1, 0.1}, 0));
  BlueprintLink& rod = bp.links[1];
  rod.pieces.push_back(slab({-1e-4, -0.6, -1e-4}, {1e-4, 0.4, 1e-4}, 0));
  rod.joint = JointType::Revolute;
  rod.pivot = Vec3(0, -0.6, 0);
  rod.axis = Vec3::UnitZ();
  rod.upper = M_PI / 2;
  Blueprint a = bp;
  fit_limits_into_box(a, 0.8);
  EXPECT_NEAR(a.links[1].upper, 0.92, 1e-12);
  EXPECT_EQ(a.links[1].lower, 0.0);
  // Reach 0.3 cuts the rod at rest (tip at y = 0.4): no visible range remains, which is an error.
  Blueprint b = bp;
  EXPECT_THROW(fit_limits_into_box(b, 0.3), std::runtime_error);
}

TEST(ProceduralFit, PrismaticRangeStopsAtTheBox) {
  Blueprint bp;
  bp.category = "Test";
  bp.links.resize(2);
  bp.links[0].pieces.push_back(slab({-1, -1, -1}, {1, 1, 1}, 0));
  BlueprintLink& d = bp.links[1];
  d.pieces.push_back(slab({0.0, -0.5, -0.5}, {1.0, 0.5, 0.5}, 0));
  d.joint = JointType::Prismatic;
  d.axis = Vec3::UnitX();
  d.upper = 2.0;
  fit_limits_into_box(bp, 1.455);
  // x_max = 1 + q <= 1.455; sampled in steps of 2/200 = 0.01, the last safe sample is 0.45.
  EXPECT_NEAR(bp.links[1].upper, 0.45, 1e-9);
}

}  // namespace
}  // namespace sfa::datagen::procedural
