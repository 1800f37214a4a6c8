// Convex mesh pieces the procedural objects are built from: boxes (slabs, bars) and low-poly prisms (discs,
// knobs, cylinders). Every piece is convex and becomes its own OBJ file, so it is one <collision> element and
// Bullet's convex hull of it is exact; hollow shapes (carcasses, drawers, pots) are unions of such slabs.
#pragma once
#include <Eigen/Geometry>
#include <array>
#include <vector>

namespace sfa::datagen::procedural {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

struct Piece {
  std::vector<Vec3> vertices;              // object frame, rest state
  std::vector<std::array<int, 3>> faces;   // counter-clockwise seen from outside
  int material = 0;                        // index into Blueprint::materials
};

// Box with full edge lengths `size` along the columns of `rotation`, centred at `center`.
Piece box_piece(const Vec3& center, const Vec3& size, int material, const Mat3& rotation = Mat3::Identity());
// Axis-aligned box spanning [lo, hi].
Piece slab(const Vec3& lo, const Vec3& hi, int material);
// Right prism with a regular `segments`-gon cross-section (a low-poly cylinder) of circumradius `radius`.
Piece prism_piece(const Vec3& center, const Vec3& axis, double radius, double length, int segments, int material);

enum class Face { PosX, NegX, PosY, NegY, PosZ, NegZ };

// Open-topped (or open-fronted...) box: the slabs of wall thickness `wall` lining the inside of [lo, hi] on every
// face except `open`. Slabs do not overlap each other, so the inside is empty.
void add_open_box(std::vector<Piece>& out, const Vec3& lo, const Vec3& hi, double wall, Face open, int material);
// Hollow vertical cylinder wall: `segments` box slabs around the z axis through `bottom_center`, outer radius
// `radius`, thickness `wall`, height `height`; neighbouring slabs overlap slightly inside so there are no gaps.
void add_ring_wall(std::vector<Piece>& out, const Vec3& bottom_center, double radius, double wall, double height,
                   int segments, int material);

Mat3 rotation_about(const Vec3& axis, double angle);

}  // namespace sfa::datagen::procedural
