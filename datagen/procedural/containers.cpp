// Open-topped vessels (hollow: wall slabs around an empty inside) closed by a lid: hinged at the back edge (Box,
// TrashCan, electric Kettle), flaps hinged at the top edges (Box), or lifted straight off (KitchenPot, stovetop
// Kettle). Round vessels are rings of box slabs (convex pieces) around a polygonal bottom.
#include <algorithm>
#include <cmath>

#include "datagen/procedural/category_builders.h"
#include "datagen/procedural/parts.h"

namespace sfa::datagen::procedural {
namespace {

constexpr int kRoundSegments = 12;

// Round hollow vessel: bottom disc + ring wall, from z = z0 to z0 + height.
void add_round_vessel(std::vector<Piece>& out, double z0, double radius, double wall, double height, int m) {
  out.push_back(prism_piece({0, 0, z0 + wall / 2}, Vec3::UnitZ(), radius - wall, wall, kRoundSegments, m));
  add_ring_wall(out, {0, 0, z0}, radius, wall, height, kRoundSegments, m);
}

// Outer radius of the ring wall's polygon corners (the slabs are tangent to `radius`).
double ring_corner_radius(double radius) { return radius / std::cos(M_PI / kRoundSegments); }

BlueprintLink lifting_lid(std::vector<Piece> pieces, const Vec3& at, double travel) {
  BlueprintLink l;
  l.semantic = "lid";
  l.pieces = std::move(pieces);
  l.joint = JointType::Prismatic;
  l.axis = Vec3::UnitZ();
  l.pivot = at;
  l.upper = travel;
  return l;
}

}  // namespace

Blueprint build_box(core::Mt19937Rng& rng) {
  Blueprint bp = new_blueprint("Box", "box_body", "free");
  // The lid is hinged along the longer side (y), so it swings through the shorter depth D.
  const double side_a = rng.uniform(0.2, 0.6), side_b = rng.uniform(0.2, 0.5), H = rng.uniform(0.12, 0.4);
  const double W = std::max(side_a, side_b), D = std::min(side_a, side_b);
  const double t = rng.uniform(0.006, 0.015);
  const Palette pal = rng.pick(std::vector<Palette>{Palette::Wood, Palette::Painted, Palette::Plastic});
  const int body_m = bp.add_material("body", random_color(rng, pal));
  const int lid_m = rng.chance(0.6) ? body_m : bp.add_material("lid", random_color(rng, pal));
  const int handle_m = bp.add_material("handle", random_color(rng, Palette::Metal));
  std::vector<Piece>& body = bp.body().pieces;
  const double u = rng.uniform();
  const bool flaps = u < 0.3, chest = u > 0.75 && H > 0.2;
  if (!chest) {
    add_open_box(body, {-D / 2, -W / 2, 0}, {D / 2, W / 2, H}, t, Face::PosZ, body_m);
  } else {
    // Chest: lidded top compartment above a row of 1-2 drawers; the front wall covers only the top part.
    const double hd = H * rng.uniform(0.3, 0.42);
    body.push_back(slab({-D / 2, -W / 2, 0}, {D / 2, W / 2, t}, body_m));
    body.push_back(slab({-D / 2, -W / 2, t}, {-D / 2 + t, W / 2, H}, body_m));
    body.push_back(slab({-D / 2 + t, -W / 2, t}, {D / 2, -W / 2 + t, H}, body_m));
    body.push_back(slab({-D / 2 + t, W / 2 - t, t}, {D / 2, W / 2, H}, body_m));
    body.push_back(slab({D / 2 - t, -W / 2 + t, hd}, {D / 2, W / 2 - t, H}, body_m));
    body.push_back(slab({-D / 2 + t, -W / 2 + t, hd - t}, {D / 2, W / 2 - t, hd}, body_m));
    const Compartment row{D / 2, -D / 2 + t, -W / 2 + t, W / 2 - t, t, hd - t, t};
    DrawerStyle ds{t, 0.004, 0.002, HandleStyle::Knob, 0.006, lid_m, body_m, handle_m};
    if (W > 0.3 && rng.chance(0.5)) {
      body.push_back(slab({-D / 2 + t, -t / 2, t}, {D / 2, t / 2, hd - t}, body_m));
      Compartment l = row, r = row;
      l.y1 = -t / 2;
      r.y0 = t / 2;
      bp.links.push_back(make_drawer(rng, l, ds, 0.7));
      bp.links.push_back(make_drawer(rng, r, ds, 0.7));
    } else {
      bp.links.push_back(make_drawer(rng, row, ds, 0.7));
    }
  }
  const double lid_t = std::max(t, rng.uniform(0.008, 0.02));
  if (flaps) {
    // Two flaps meeting in the middle, each hinged at its outer top edge, opening outwards past vertical.
    const double g = 0.003, angle = rng.uniform(2.0, 2.8);
    BlueprintLink back = make_back_hinged_lid({slab({-D / 2, -W / 2, H}, {-g / 2, W / 2, H + t}, lid_m)}, -D / 2, H, angle);
    back.semantic = "flap";
    BlueprintLink front = back;
    front.pieces = {slab({g / 2, -W / 2, H}, {D / 2, W / 2, H + t}, lid_m)};
    front.pivot = Vec3(D / 2, 0, H);
    front.axis = Vec3::UnitY();  // (s<0, 0, 0) about +y by a positive angle rises
    bp.links.push_back(back);
    bp.links.push_back(front);
  } else {
    const double o = rng.uniform(0.0, 0.01);
    std::vector<Piece> lid = {slab({-D / 2 - o, -W / 2 - o, H}, {D / 2 + o, W / 2 + o, H + lid_t}, lid_m)};
    if (rng.chance(0.5)) add_handle(lid, HandleStyle::Lip, {D / 2 + o, 0, H + lid_t / 2}, Vec3::UnitX(), Vec3::UnitY(),
                                    0.3 * W, 0.006, handle_m);
    bp.links.push_back(make_back_hinged_lid(lid, -D / 2 - o, H, rng.uniform(1.5, 2.2)));
  }
  return bp;
}

Blueprint build_trash_can(core::Mt19937Rng& rng) {
  Blueprint bp = new_blueprint("TrashCan", "trashcan_body", "heavy");
  const bool round = rng.chance(0.45), pedal = rng.chance(0.5);
  const double W = rng.uniform(0.25, 0.45), D = round ? W : rng.uniform(0.22, 0.4), H = rng.uniform(0.35, 0.75);
  const double t = rng.uniform(0.006, 0.012), feet = pedal ? rng.uniform(0.03, 0.05) : 0.0;
  const int body_m = bp.add_material("body", random_color(rng, rng.chance(0.5) ? Palette::Plastic : Palette::Metal));
  const int lid_m = rng.chance(0.5) ? body_m : bp.add_material("lid", random_color(rng, Palette::Plastic));
  const int dark = bp.add_material("pedal", random_color(rng, Palette::Black));
  std::vector<Piece>& body = bp.body().pieces;
  const double R = W / 2, front = round ? R : D / 2;
  if (round) add_round_vessel(body, feet, R, t, H, body_m);
  else add_open_box(body, {-D / 2, -W / 2, feet}, {D / 2, W / 2, feet + H}, t, Face::PosZ, body_m);
  if (feet > 0)
    for (double a : {0.25, 0.75, 1.25, 1.75}) {
      const Vec3 c = round ? Vec3(0.8 * R * std::cos(a * M_PI), 0.8 * R * std::sin(a * M_PI), feet / 2)
                           : Vec3((D / 2 - 0.02) * (a < 1 ? 1 : -1), (W / 2 - 0.02) * (a == 0.25 || a == 1.75 ? 1 : -1), feet / 2);
      body.push_back(box_piece(c, {0.025, 0.025, feet}, dark));
    }
  const double o = rng.uniform(0.003, 0.012), lid_t = rng.uniform(0.01, 0.02), top = feet + H;
  if (!round && rng.chance(0.6)) {
    // Butterfly lid: two halves hinged at the side (+-y) top edges, each swinging up and out through only half the
    // width, which keeps tall cans' lids inside the grid box.
    const double angle = rng.uniform(1.4, 2.0), g = 0.003;
    for (double s : {-1.0, 1.0}) {
      BlueprintLink half;
      half.semantic = "lid";
      const double y_hinge = s * (W / 2 + o);
      half.pieces.push_back(slab({-D / 2 - o, s > 0 ? g / 2 : y_hinge, top}, {D / 2 + o, s > 0 ? y_hinge : -g / 2, top + lid_t}, lid_m));
      half.joint = JointType::Revolute;
      half.pivot = Vec3(0, y_hinge, top);
      // (0, -r, 0) from the +y hinge about -x by a positive angle rises (+z); mirrored for the -y half.
      half.axis = Vec3(s > 0 ? -1.0 : 1.0, 0, 0);
      half.upper = angle;
      bp.links.push_back(half);
    }
  } else {
  std::vector<Piece> lid;
  double back_x;
  if (round) {
    const double lr = ring_corner_radius(R) + o;
    lid.push_back(prism_piece({0, 0, top + lid_t / 2}, Vec3::UnitZ(), lr, lid_t, kRoundSegments, lid_m));
    back_x = -lr;  // the 12-gon has a corner at angle pi
  } else {
    lid.push_back(slab({-D / 2 - o, -W / 2 - o, top}, {D / 2 + o, W / 2 + o, top + lid_t}, lid_m));
    back_x = -D / 2 - o;
  }
  if (rng.chance(0.6)) add_handle(lid, HandleStyle::Lip, {-back_x, 0, top + lid_t / 2}, Vec3::UnitX(), Vec3::UnitY(),
                                  0.3 * W, 0.008, lid_m);
  bp.links.push_back(make_back_hinged_lid(lid, back_x, top, rng.uniform(1.3, 1.9)));
  }
  if (pedal) {
    // Pedal under the front edge, hinged at its top back edge, pressed down by rotating about +y.
    const double lp = rng.uniform(0.05, 0.09), tp = 0.01, zp = 0.4 * feet + tp, pw = W * rng.uniform(0.3, 0.45);
    BlueprintLink p;
    p.semantic = "pedal";
    p.pieces.push_back(slab({front, -pw / 2, zp - tp}, {front + lp, pw / 2, zp}, dark));
    p.joint = JointType::Revolute;
    p.pivot = Vec3(front, 0, zp);
    p.axis = Vec3::UnitY();
    p.upper = rng.uniform(0.4, 0.55);
    bp.links.push_back(p);
  }
  return bp;
}

Blueprint build_kitchen_pot(core::Mt19937Rng& rng) {
  Blueprint bp = new_blueprint("KitchenPot", "pot_body", "free");
  const double R = rng.uniform(0.08, 0.16), H = R * rng.uniform(0.8, 1.6), t = rng.uniform(0.004, 0.008);
  const int metal = bp.add_material("metal", random_color(rng, rng.chance(0.7) ? Palette::Metal : Palette::Painted));
  const int grip = bp.add_material("grip", random_color(rng, rng.chance(0.5) ? Palette::Black : Palette::Metal));
  const int lid_m = rng.chance(0.5) ? metal : bp.add_material("lid", random_color(rng, rng.chance(0.5) ? Palette::Glass : Palette::Metal));
  std::vector<Piece>& body = bp.body().pieces;
  add_round_vessel(body, 0, R, t, H, metal);
  const double zh = H * rng.uniform(0.7, 0.85);
  if (rng.chance(0.3)) {  // saucepan: one long handle
    const double len = R * rng.uniform(1.2, 1.8);
    body.push_back(slab({-0.012, R - t, zh - 0.008}, {0.012, R + len, zh + 0.008}, grip));
  } else {  // two side lugs
    const double len = rng.uniform(0.025, 0.05), w = rng.uniform(0.04, 0.08);
    for (double s : {-1.0, 1.0})
      body.push_back(box_piece({0, s * (R - t + len / 2), zh}, {w, len + t, 0.012}, grip));
  }
  // Lid: a disc resting on the rim with a lip inside it and a knob or bar on top; lifted straight up.
  const double lid_t = rng.uniform(0.004, 0.01);
  std::vector<Piece> lid;
  lid.push_back(prism_piece({0, 0, H + lid_t / 2}, Vec3::UnitZ(), ring_corner_radius(R) + 0.004, lid_t, kRoundSegments, lid_m));
  lid.push_back(prism_piece({0, 0, H - 0.005}, Vec3::UnitZ(), (R - t) * std::cos(M_PI / kRoundSegments) - 0.004, 0.01,
                            kRoundSegments, lid_m));
  if (rng.chance(0.6)) add_handle(lid, HandleStyle::Knob, {0, 0, H + lid_t}, Vec3::UnitZ(), Vec3::UnitX(), 0, 0.01, grip);
  else add_handle(lid, HandleStyle::Bar, {0, 0, H + lid_t}, Vec3::UnitZ(), Vec3::UnitY(), 0.6 * R, 0.008, grip);
  bp.links.push_back(lifting_lid(lid, {0, 0, H}, H * rng.uniform(0.6, 1.2)));
  return bp;
}

Blueprint build_kettle(core::Mt19937Rng& rng) {
  Blueprint bp = new_blueprint("Kettle", "kettle_body", "free");
  const double R = rng.uniform(0.07, 0.11), H = R * rng.uniform(1.4, 2.2), t = 0.004;
  const int body_m = bp.add_material("body", random_color(rng, rng.pick(std::vector<Palette>{Palette::Metal, Palette::Plastic, Palette::Painted})));
  const int dark = bp.add_material("handle", random_color(rng, Palette::Black));
  std::vector<Piece>& body = bp.body().pieces;
  add_round_vessel(body, 0, R, t, H, body_m);
  const bool electric = rng.chance(0.6);
  const double corner = ring_corner_radius(R);
  // Spout at the front: a tilted bar rising out of the wall.
  const double spout_len = R * rng.uniform(0.5, 0.8), tilt = rng.uniform(0.5, 0.9);
  const Vec3 dir(std::cos(tilt), 0, std::sin(tilt));
  // Its top end stays below the rim so the lid never meets it.
  const double spout_z = std::min(H * (electric ? 0.8 : 0.45), H - spout_len * std::sin(tilt) - 0.02);
  const Vec3 spout_base(R - 0.01, 0, spout_z);
  body.push_back(box_piece(spout_base + dir * spout_len / 2, {spout_len, 0.025, 0.02}, body_m,
                           rotation_about(Vec3::UnitY(), -tilt)));
  const double lid_t = 0.008, knob_h = 0.015;
  std::vector<Piece> lid;
  lid.push_back(prism_piece({0, 0, H + lid_t / 2}, Vec3::UnitZ(), corner + 0.003, lid_t, kRoundSegments, body_m));
  lid.push_back(prism_piece({0, 0, H + lid_t + knob_h / 2}, Vec3::UnitZ(), 0.012, knob_h, 8, dark));
  if (electric) {
    // Side handle at the back, below the rim, so the back-hinged lid clears it.
    const double reach = rng.uniform(0.04, 0.06), top_arm = H - 0.015, low_arm = H * rng.uniform(0.2, 0.35);
    for (double z : {top_arm, low_arm}) body.push_back(slab({-corner - reach, -0.012, z - 0.012}, {-R + t, 0.012, z}, dark));
    body.push_back(slab({-corner - reach, -0.012, low_arm - 0.012}, {-corner - reach + 0.018, 0.012, top_arm}, dark));
    body.push_back(slab({-R, -0.35 * R, -0.015}, {R, 0.35 * R, 0.0}, dark));  // power base plate
    bp.links.push_back(make_back_hinged_lid(lid, -corner - 0.003, H, rng.uniform(1.0, 1.45)));
  } else {
    // Stovetop kettle: a bail handle pivoting on two bosses folds to the back; the lid lifts off beneath it.
    const double hb = R * rng.uniform(1.25, 1.5), arm_y = corner + 0.02, zp = H - 0.01;
    for (double s : {-1.0, 1.0}) body.push_back(prism_piece({0, s * (corner + 0.008), zp}, Vec3::UnitY(), 0.007, 0.016, 8, dark));
    BlueprintLink bail;
    bail.semantic = "handle";
    for (double s : {-1.0, 1.0}) bail.pieces.push_back(slab({-0.006, s * arm_y - 0.004, zp - 0.006}, {0.006, s * arm_y + 0.004, zp + hb}, dark));
    bail.pieces.push_back(slab({-0.008, -arm_y + 0.004, zp + hb - 0.012}, {0.008, arm_y - 0.004, zp + hb}, dark));
    bail.joint = JointType::Revolute;
    bail.pivot = Vec3(0, 0, zp);
    bail.axis = -Vec3::UnitY();  // (0,0,r) about -y by a positive angle goes to -x, away from the spout
    bail.upper = rng.uniform(1.2, 1.5);
    bp.links.push_back(bail);
    const double clearance = (zp + hb - 0.012) - (H + lid_t + knob_h) - 0.01;
    bp.links.push_back(lifting_lid(lid, {0, 0, H}, clearance));
  }
  return bp;
}

}  // namespace sfa::datagen::procedural
