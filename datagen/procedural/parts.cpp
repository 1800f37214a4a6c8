#include "datagen/procedural/parts.h"

#include <cmath>

namespace sfa::datagen::procedural {

Vec3 random_color(core::Mt19937Rng& rng, Palette palette) {
  auto jitter = [&](Vec3 c, double a) {
    for (int i = 0; i < 3; ++i) c[i] += rng.uniform(-a, a);
    return c.cwiseMax(0.0).cwiseMin(1.0);
  };
  switch (palette) {
    case Palette::Wood: {
      const double t = rng.uniform();  // light birch .. dark walnut
      return jitter(Vec3(0.78, 0.60, 0.40) * (1 - t) + Vec3(0.36, 0.22, 0.12) * t, 0.03);
    }
    case Palette::Painted: {
      static const std::vector<Vec3> base = {{0.92, 0.92, 0.90}, {0.20, 0.24, 0.30}, {0.55, 0.65, 0.60},
                                             {0.70, 0.20, 0.18}, {0.25, 0.40, 0.62}, {0.85, 0.78, 0.55}};
      return jitter(rng.pick(base), 0.04);
    }
    case Palette::Appliance: {
      static const std::vector<Vec3> base = {{0.93, 0.93, 0.93}, {0.75, 0.76, 0.78}, {0.15, 0.15, 0.16},
                                             {0.60, 0.62, 0.64}};
      return jitter(rng.pick(base), 0.02);
    }
    case Palette::Metal: return jitter(Vec3::Constant(rng.uniform(0.6, 0.85)), 0.02);
    case Palette::DarkMetal: return jitter(Vec3::Constant(rng.uniform(0.2, 0.4)), 0.02);
    case Palette::Plastic: {
      static const std::vector<Vec3> base = {{0.85, 0.15, 0.15}, {0.15, 0.45, 0.85}, {0.15, 0.65, 0.30},
                                             {0.95, 0.75, 0.10}, {0.10, 0.10, 0.10}, {0.90, 0.45, 0.10},
                                             {0.55, 0.25, 0.65}};
      return jitter(rng.pick(base), 0.05);
    }
    case Palette::Glass: return jitter(Vec3(0.12, 0.16, 0.20), 0.03);
    case Palette::Black: return jitter(Vec3::Constant(0.08), 0.03);
  }
  return Vec3::Constant(0.5);
}

HandleStyle random_handle_style(core::Mt19937Rng& rng) {
  const double u = rng.uniform();
  return u < 0.5 ? HandleStyle::Bar : u < 0.8 ? HandleStyle::Knob : HandleStyle::Lip;
}

void add_handle(std::vector<Piece>& out, HandleStyle style, const Vec3& at, const Vec3& normal, const Vec3& along,
                double length, double thickness, int material) {
  const Vec3 n = normal.normalized(), a = along.normalized(), third = n.cross(a);
  Mat3 frame;
  frame << a, n, third;  // box local x = along, y = normal, z = third
  switch (style) {
    case HandleStyle::Bar: {
      const double standoff = 2.0 * thickness;
      for (double side : {-1.0, 1.0})
        out.push_back(box_piece(at + a * side * (length / 2 - thickness / 2) + n * standoff / 2,
                                {thickness, standoff, thickness}, material, frame));
      out.push_back(box_piece(at + n * (standoff + thickness / 2), {length, thickness, thickness}, material, frame));
      break;
    }
    case HandleStyle::Knob: {
      const double r = 1.5 * thickness, h = 2.5 * thickness;
      out.push_back(prism_piece(at + n * h / 2, n, r, h, 8, material));
      break;
    }
    case HandleStyle::Lip:
      out.push_back(box_piece(at + n * thickness * 0.75, {length, 1.5 * thickness, 0.8 * thickness}, material, frame));
      break;
  }
}

BlueprintLink make_drawer(core::Mt19937Rng& rng, const Compartment& c, const DrawerStyle& s, double travel_fraction) {
  BlueprintLink d;
  d.semantic = "drawer";
  // Overlay front: covers the opening and half the surrounding walls, leaving a gap to the neighbours.
  const double hw = c.wall / 2 - s.clearance;
  const Vec3 front_lo(c.front_x, c.y0 - hw, c.z0 - hw), front_hi(c.front_x + s.front_thickness, c.y1 + hw, c.z1 + hw);
  d.pieces.push_back(slab(front_lo, front_hi, s.front_material));
  const double box_back = c.back_x + s.clearance + (c.front_x - c.back_x) * rng.uniform(0.0, 0.08);
  const double box_top = c.z1 - s.clearance - (c.z1 - c.z0) * rng.uniform(0.05, 0.25);
  add_open_box(d.pieces, {box_back, c.y0 + s.clearance, c.z0 + s.clearance}, {c.front_x - 1e-4, c.y1 - s.clearance, box_top},
               s.box_wall, Face::PosZ, s.box_material);
  const Vec3 center((front_lo + front_hi) / 2);
  const double width = c.y1 - c.y0;
  add_handle(d.pieces, s.handle, {front_hi.x(), center.y(), center.z() + (c.z1 - c.z0) * 0.15 * (s.handle == HandleStyle::Lip)},
             Vec3::UnitX(), Vec3::UnitY(), std::min(0.5 * width, 0.6 * (c.z1 - c.z0) + 0.3 * width),
             s.handle_thickness, s.handle_material);
  d.joint = JointType::Prismatic;
  d.axis = Vec3::UnitX();
  d.pivot = center;
  d.lower = 0;
  d.upper = travel_fraction * (c.front_x - box_back);
  return d;
}

BlueprintLink make_side_door(const Vec3& lo, const Vec3& hi, bool hinge_low_y, double hinge_y, const DoorStyle& s,
                             double max_angle) {
  BlueprintLink d;
  d.semantic = "door";
  d.pieces.push_back(slab(lo, hi, s.panel_material));
  // Handle near the free edge, vertical.
  const double free_y = hinge_low_y ? hi.y() - 0.12 * (hi.y() - lo.y()) : lo.y() + 0.12 * (hi.y() - lo.y());
  const double height = hi.z() - lo.z();
  add_handle(d.pieces, s.handle, {hi.x(), free_y, (lo.z() + hi.z()) / 2}, Vec3::UnitX(), Vec3::UnitZ(),
             std::min(0.4 * height, 0.3), s.handle_thickness, s.handle_material);
  d.joint = JointType::Revolute;
  // Axis in the plane of the back face. With the hinge at low y the free edge must swing to +x: rotating
  // (0, r, 0) about -z by a positive angle gives +x, so the axis is -z; mirrored for a hinge at high y.
  d.pivot = Vec3(lo.x(), hinge_y, lo.z());
  d.axis = Vec3(0, 0, hinge_low_y ? -1.0 : 1.0);
  d.lower = 0;
  d.upper = max_angle;
  return d;
}

BlueprintLink make_bottom_door(const Vec3& lo, const Vec3& hi, const DoorStyle& s, double max_angle) {
  BlueprintLink d;
  d.semantic = "door";
  d.pieces.push_back(slab(lo, hi, s.panel_material));
  add_handle(d.pieces, s.handle == HandleStyle::Knob ? HandleStyle::Bar : s.handle,
             {hi.x(), (lo.y() + hi.y()) / 2, hi.z() - 0.08 * (hi.z() - lo.z())}, Vec3::UnitX(), Vec3::UnitY(),
             0.6 * (hi.y() - lo.y()), s.handle_thickness, s.handle_material);
  d.joint = JointType::Revolute;
  // Rotating (0, 0, r) about +y by a positive angle gives +x: the top falls towards the front.
  d.pivot = Vec3(lo.x(), lo.y(), lo.z());
  d.axis = Vec3::UnitY();
  d.lower = 0;
  d.upper = max_angle;
  return d;
}

BlueprintLink make_back_hinged_lid(std::vector<Piece> pieces, double hinge_x, double hinge_z, double max_angle) {
  BlueprintLink l;
  l.semantic = "lid";
  l.pieces = std::move(pieces);
  l.joint = JointType::Revolute;
  // Rotating (s, 0, 0) with s > 0 about -y by a positive angle lifts it (+z): the front edge rises.
  l.pivot = Vec3(hinge_x, 0, hinge_z);
  l.axis = -Vec3::UnitY();
  l.lower = 0;
  l.upper = max_angle;
  return l;
}

}  // namespace sfa::datagen::procedural
