// Hand tools lying flat (blade plane = XY, Z up): scissors and pliers are two rigid pieces (blade/jaw + handle)
// in two Z layers crossing at a pivot, the second rotating about the pivot's Z axis; a folding knife has its
// blade(s) between the two handle scales, rotating out about a Z pin at the handle's end.
#include <algorithm>
#include <cmath>

#include "datagen/procedural/category_builders.h"
#include "datagen/procedural/parts.h"

namespace sfa::datagen::procedural {
namespace {

// A bar in the XY plane from a to b (z centre z, full width w, full thickness h).
Piece bar(const Vec3& a, const Vec3& b, double w, double h, int m) {
  const Vec3 d = b - a;
  return box_piece((a + b) / 2, {d.norm(), w, h}, m, rotation_about(Vec3::UnitZ(), std::atan2(d.y(), d.x())));
}

struct PivotToolShape {
  double length, blade_len, blade_w, layer_t, ring_r;  // ring_r = 0: straight handles with grips (pliers)
  double handle_spread;
};

// Piece with its blade along +X from the pivot at the origin and its handle to -X on the `side` (+1/-1) of Y,
// in the layer z in [z0, z0 + layer_t].
std::vector<Piece> pivot_tool_piece(const PivotToolShape& s, double side, double z0, int blade_m, int grip_m) {
  std::vector<Piece> out;
  const double zc = z0 + s.layer_t / 2, handle_len = s.length - s.blade_len;
  out.push_back(slab({-0.06 * s.length, -s.blade_w / 2, z0}, {s.blade_len, s.blade_w / 2, z0 + s.layer_t}, blade_m));
  const Vec3 root(-0.05 * s.length, 0, zc);
  if (s.ring_r > 0) {
    const double band = 0.3 * s.ring_r;
    const Vec3 c(-handle_len + s.ring_r, side * s.handle_spread, z0);
    add_ring_wall(out, c, s.ring_r, band, s.layer_t, 6, grip_m);
    const Vec3 cz(c.x(), c.y(), zc);
    out.push_back(bar(root, cz + (root - cz).normalized() * (s.ring_r - band), 0.6 * s.blade_w, s.layer_t, blade_m));
  } else {
    const Vec3 end(-handle_len, side * s.handle_spread, zc);
    out.push_back(bar(root, end, 0.5 * s.blade_w, s.layer_t, blade_m));
    const Vec3 g0 = root + 0.35 * (end - root);
    // The grip is thicker outwards only (away from the other layer) so the two layers never meet.
    const double extra = 0.3 * s.layer_t;
    Piece grip = bar(g0, end, 0.8 * s.blade_w, s.layer_t + extra, grip_m);
    for (Vec3& v : grip.vertices) v.z() += (side > 0 ? 1 : -1) * extra / 2;
    out.push_back(grip);
  }
  return out;
}

Blueprint pivot_tool(core::Mt19937Rng& rng, const std::string& category, const PivotToolShape& s, double open_angle) {
  Blueprint bp = new_blueprint(category, category == "Scissors" ? "blade" : "leg", "free");
  const int blade_m = bp.add_material("steel", random_color(rng, Palette::Metal));
  const int grip_m = bp.add_material("grip", random_color(rng, Palette::Plastic));
  const double gap = 0.1 * s.layer_t;
  bp.body().pieces = pivot_tool_piece(s, -1, 0, blade_m, grip_m);
  bp.body().pieces.push_back(prism_piece({0, 0, -0.25 * s.layer_t}, Vec3::UnitZ(), 0.35 * s.blade_w, 0.5 * s.layer_t, 8, blade_m));
  BlueprintLink other;
  other.semantic = category == "Scissors" ? "blade" : "leg";
  other.pieces = pivot_tool_piece(s, +1, s.layer_t + gap, blade_m, grip_m);
  other.pieces.push_back(prism_piece({0, 0, 2.25 * s.layer_t + gap}, Vec3::UnitZ(), 0.35 * s.blade_w, 0.5 * s.layer_t, 8, blade_m));
  other.joint = JointType::Revolute;
  // About -z a positive angle turns this blade towards -y and its handle (at +y) further out: opening.
  other.pivot = Vec3::Zero();
  other.axis = -Vec3::UnitZ();
  other.upper = open_angle;
  bp.links.push_back(other);
  return bp;
}

}  // namespace

Blueprint build_scissors(core::Mt19937Rng& rng) {
  PivotToolShape s;
  s.length = rng.uniform(0.12, 0.22);
  s.blade_len = s.length * rng.uniform(0.45, 0.58);
  s.blade_w = s.length * rng.uniform(0.07, 0.1);
  s.layer_t = s.length * rng.uniform(0.02, 0.035);
  s.ring_r = (s.length - s.blade_len) * rng.uniform(0.28, 0.35);
  s.handle_spread = s.ring_r * rng.uniform(0.7, 1.0);
  return pivot_tool(rng, "Scissors", s, rng.uniform(0.5, 0.9));
}

Blueprint build_pliers(core::Mt19937Rng& rng) {
  PivotToolShape s;
  s.length = rng.uniform(0.14, 0.25);
  s.blade_len = s.length * rng.uniform(0.22, 0.32);
  s.blade_w = s.length * rng.uniform(0.1, 0.15);
  s.layer_t = s.length * rng.uniform(0.04, 0.06);
  s.ring_r = 0;
  s.handle_spread = s.length * rng.uniform(0.06, 0.12);
  return pivot_tool(rng, "Pliers", s, rng.uniform(0.35, 0.55));
}

Blueprint build_knife(core::Mt19937Rng& rng) {
  Blueprint bp = new_blueprint("Knife", "knife_body", "free");
  const double Lh = rng.uniform(0.08, 0.13), wh = Lh * rng.uniform(0.18, 0.25);
  const double ts = Lh * rng.uniform(0.025, 0.04), tb = Lh * rng.uniform(0.012, 0.02), g = 0.15 * tb;
  const bool two_blades = rng.chance(0.3);
  const int scale_m = bp.add_material("scale", random_color(rng, rng.pick(std::vector<Palette>{Palette::Wood, Palette::Plastic, Palette::DarkMetal})));
  const int steel = bp.add_material("steel", random_color(rng, Palette::Metal));
  std::vector<Piece>& body = bp.body().pieces;
  // Layers bottom-up: scale, blade, (liner, blade), scale. The spine runs along the back edge (low y) in the blade
  // layers; a blade rotating its tip towards +y keeps y >= -blade_w/2 about its pivot, so it never reaches it.
  const double spine = 0.15 * wh, bw = (wh - spine - 2 * g) * rng.uniform(0.75, 0.9);
  const double yc = -wh / 2 + spine + g + bw / 2, e = 0.12 * Lh, rc = bw / 2;
  double z = 0;
  body.push_back(slab({-Lh / 2, -wh / 2, z}, {Lh / 2, wh / 2, z + ts}, scale_m));
  z += ts;
  const int layers = two_blades ? 2 : 1;
  const double blade_zone = layers * (tb + 2 * g) + (layers - 1) * tb;
  body.push_back(slab({-Lh / 2, -wh / 2, z}, {Lh / 2, -wh / 2 + spine, z + blade_zone}, steel));
  for (int k = 0; k < layers; ++k) {
    const double zb = z + k * (2 * tb + 2 * g) + g;  // liner of thickness tb between blade layers
    if (k > 0) body.push_back(slab({-Lh / 2, -wh / 2 + spine, zb - g - tb}, {Lh / 2, wh / 2, zb - g}, steel));
    const double dir = k == 0 ? 1 : -1;  // blade 0 pivots at +x end and folds towards -x; blade 1 the opposite
    const Vec3 pivot(dir * (Lh / 2 - e), yc, zb);
    const double Lb = (Lh - 2 * e) * rng.uniform(0.8, 0.95);
    BlueprintLink blade;
    blade.semantic = "blade";
    const double x_tip = pivot.x() - dir * Lb;
    blade.pieces.push_back(slab({std::min(pivot.x(), x_tip), yc - bw / 2, zb}, {std::max(pivot.x(), x_tip), yc + bw / 2, zb + tb}, steel));
    blade.pieces.push_back(prism_piece({pivot.x(), yc, zb + tb / 2}, Vec3::UnitZ(), rc, tb, 8, steel));
    blade.joint = JointType::Revolute;
    blade.pivot = pivot;
    // Tip at -x (blade 0) turns towards +y for a positive angle about -z; blade 1 (tip at +x) about +z.
    blade.axis = Vec3(0, 0, dir > 0 ? -1.0 : 1.0);
    blade.upper = rng.uniform(2.6, 3.1);
    bp.links.push_back(blade);
  }
  z += blade_zone;
  body.push_back(slab({-Lh / 2, -wh / 2, z}, {Lh / 2, wh / 2, z + ts}, scale_m));
  return bp;
}

}  // namespace sfa::datagen::procedural
