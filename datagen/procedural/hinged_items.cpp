// Single-hinge objects: laptop screen about the back edge of the base, eyeglass temples about the frame's end
// pieces, a lighter's cap about its side edge, a folding chair's seat about its back edge (and its front leg
// frame about the top of the front legs).
#include <algorithm>
#include <cmath>

#include "datagen/procedural/category_builders.h"
#include "datagen/procedural/parts.h"

namespace sfa::datagen::procedural {

Blueprint build_laptop(core::Mt19937Rng& rng) {
  Blueprint bp = new_blueprint("Laptop", "laptop_base", "free");
  const double W = rng.uniform(0.28, 0.4), D = W * rng.uniform(0.6, 0.7);
  const double hb = rng.uniform(0.012, 0.025), hs = rng.uniform(0.005, 0.01), gap = 0.002, panel = 0.001;
  const int shell = bp.add_material("shell", random_color(rng, rng.chance(0.6) ? Palette::Metal : Palette::Black));
  const int keys = bp.add_material("keys", random_color(rng, Palette::Black));
  const int screen_m = bp.add_material("screen", random_color(rng, Palette::Glass));
  std::vector<Piece>& body = bp.body().pieces;
  body.push_back(slab({-D / 2, -W / 2, 0}, {D / 2, W / 2, hb}, shell));
  // Keyboard and touchpad, sunk into the top face (they never rise into the closed screen).
  body.push_back(slab({-D / 2 + 0.08 * D, -W / 2 + 0.06 * W, hb - 0.001}, {0.15 * D, W / 2 - 0.06 * W, hb + 0.0005}, keys));
  body.push_back(slab({0.2 * D, -0.15 * W, hb - 0.001}, {D / 2 - 0.06 * D, 0.15 * W, hb + 0.0005}, keys));
  BlueprintLink screen;
  screen.semantic = "screen";
  const double z0 = hb + gap;
  screen.pieces.push_back(slab({-D / 2 + 0.04 * D, -W / 2 + 0.03 * W, z0}, {D / 2 - 0.04 * D, W / 2 - 0.03 * W, z0 + panel}, screen_m));
  screen.pieces.push_back(slab({-D / 2, -W / 2, z0 + panel}, {D / 2, W / 2, z0 + panel + hs}, shell));
  screen.joint = JointType::Revolute;
  // Hinge at the back bottom edge of the screen: about -y a positive angle lifts the front edge.
  screen.pivot = Vec3(-D / 2, 0, z0);
  screen.axis = -Vec3::UnitY();
  screen.upper = rng.uniform(1.8, 2.2);
  bp.links.push_back(screen);
  return bp;
}

Blueprint build_eyeglasses(core::Mt19937Rng& rng) {
  Blueprint bp = new_blueprint("Eyeglasses", "frame", "free");
  // Worn orientation: lenses in the YZ plane facing +X, temples reaching back along -X (rest state: open).
  const double W = rng.uniform(0.12, 0.15), hr = W * rng.uniform(0.28, 0.38), bridge = W * rng.uniform(0.1, 0.15);
  const double end = W * rng.uniform(0.04, 0.06), tf = rng.uniform(0.003, 0.006), band = rng.uniform(0.003, 0.006);
  const double ep = rng.uniform(0.006, 0.012), lens_w = (W - bridge - 2 * end) / 2;
  const int frame_m = bp.add_material("frame", random_color(rng, rng.pick(std::vector<Palette>{Palette::Black, Palette::Metal, Palette::Plastic})));
  const int lens_m = bp.add_material("lens", random_color(rng, Palette::Glass));
  std::vector<Piece>& body = bp.body().pieces;
  for (double s : {-1.0, 1.0}) {
    const double y_in = s * bridge / 2, y_out = s * (bridge / 2 + lens_w);
    const double ya = std::min(y_in, y_out), yb = std::max(y_in, y_out);
    body.push_back(slab({-tf, ya, hr / 2 - band}, {0, yb, hr / 2}, frame_m));     // top band
    body.push_back(slab({-tf, ya, -hr / 2}, {0, yb, -hr / 2 + band}, frame_m));   // bottom band
    body.push_back(slab({-tf, ya, -hr / 2 + band}, {0, ya + band, hr / 2 - band}, frame_m));
    body.push_back(slab({-tf, yb - band, -hr / 2 + band}, {0, yb, hr / 2 - band}, frame_m));
    body.push_back(slab({-0.7 * tf, ya + band, -hr / 2 + band}, {-0.3 * tf, yb - band, hr / 2 - band}, lens_m));
  }
  body.push_back(slab({-tf, -bridge / 2, 0.15 * hr}, {0, bridge / 2, 0.15 * hr + band}, frame_m));
  // End pieces reaching back from the outer rims; the temple hinges sit on their back faces.
  const double zh = hr * rng.uniform(0.1, 0.3), th = rng.uniform(0.003, 0.005), tt = rng.uniform(0.0025, 0.004);
  const double x_back = -tf - ep, Lt = W * rng.uniform(0.9, 1.05), angle = rng.uniform(1.45, 1.57);
  for (double s : {-1.0, 1.0}) {
    const double y0 = s > 0 ? W / 2 - end : -W / 2, y1 = s > 0 ? W / 2 : -W / 2 + end;
    body.push_back(slab({x_back, y0, zh - 1.2 * th}, {0, y1, zh + 1.2 * th}, frame_m));
    // The two temples sit 0.2 th apart in z so that, folded behind the lenses, they lie one above the other.
    const double zc = zh + (s > 0 ? -0.6 : 0.6) * th;
    BlueprintLink temple;
    temple.semantic = "temple";
    const double ya = s > 0 ? W / 2 - tt : -W / 2, yb = s > 0 ? W / 2 : -W / 2 + tt;
    temple.pieces.push_back(slab({x_back - Lt, ya, zc - th / 2}, {x_back, yb, zc + th / 2}, frame_m));
    temple.joint = JointType::Revolute;
    // Pivot on the inner back corner; about +z (right temple, +y) a positive angle swings the tip to -y.
    temple.pivot = Vec3(x_back, s > 0 ? ya : yb, zc);
    temple.axis = Vec3(0, 0, s > 0 ? 1.0 : -1.0);
    temple.upper = angle;
    bp.links.push_back(temple);
  }
  return bp;
}

Blueprint build_lighter(core::Mt19937Rng& rng) {
  Blueprint bp = new_blueprint("Lighter", "lighter_body", "free");
  // Flip-top lighter: hollow case (W along x, depth D along y), an insert inside, a hollow cap hinged on the case's
  // back (-y) top edge. Hinged there the cap swings through a radius of about its height, so it opens wide inside
  // the grid box (a hinge on the narrow side would sweep the whole width).
  const double W = rng.uniform(0.034, 0.04), D = rng.uniform(0.011, 0.014), Hb = rng.uniform(0.036, 0.042);
  const double Hl = rng.uniform(0.014, 0.018), t = 0.0008, g = 0.0005;
  const int case_m = bp.add_material("case", random_color(rng, rng.pick(std::vector<Palette>{Palette::Metal, Palette::Black, Palette::Painted})));
  const int insert_m = bp.add_material("insert", random_color(rng, Palette::Metal));
  std::vector<Piece>& body = bp.body().pieces;
  add_open_box(body, {-W / 2, -D / 2, 0}, {W / 2, D / 2, Hb}, t, Face::PosZ, case_m);
  body.push_back(slab({-W / 2 + t, -D / 2 + t, 0.3 * Hb}, {W / 2 - t, D / 2 - t, Hb - 0.001}, insert_m));
  BlueprintLink cap;
  cap.semantic = "lid";
  add_open_box(cap.pieces, {-W / 2, -D / 2, Hb + g}, {W / 2, D / 2, Hb + g + Hl}, t, Face::NegZ, case_m);
  cap.joint = JointType::Revolute;
  // About +x a positive angle lifts the +y side; beyond pi the cap would swing into the case, so stop before.
  cap.pivot = Vec3(0, -D / 2, Hb + g);
  cap.axis = Vec3::UnitX();
  cap.upper = rng.uniform(2.0, 2.8);
  bp.links.push_back(cap);
  return bp;
}

Blueprint build_folding_chair(core::Mt19937Rng& rng) {
  Blueprint bp = new_blueprint("FoldingChair", "chair_frame", "heavy");
  const double W = rng.uniform(0.4, 0.5), Ds = rng.uniform(0.35, 0.45), hs = rng.uniform(0.42, 0.48);
  const double hb = rng.uniform(0.78, 0.92), lw = rng.uniform(0.02, 0.03), ts = rng.uniform(0.015, 0.025);
  const double g = 0.005;
  const int frame_m = bp.add_material("frame", random_color(rng, rng.pick(std::vector<Palette>{Palette::Metal, Palette::DarkMetal, Palette::Painted})));
  const int seat_m = bp.add_material("seat", random_color(rng, rng.pick(std::vector<Palette>{Palette::Plastic, Palette::Wood})));
  std::vector<Piece>& body = bp.body().pieces;
  const double xb = -Ds / 2, xf = Ds / 2 - lw;
  // Back legs (outer pair) and backrest.
  for (double s : {-1.0, 1.0}) {
    const double y0 = s > 0 ? W / 2 - lw : -W / 2;
    body.push_back(slab({xb - lw / 2, y0, 0}, {xb + lw / 2, y0 + lw, hb}, frame_m));
  }
  const double back_h = rng.uniform(0.15, 0.25);
  body.push_back(slab({xb - lw / 2, -W / 2 + lw, hb - back_h}, {xb, W / 2 - lw, hb - 0.02}, seat_m));
  // Front leg frame (inner pair, a foot bar between them) hinged at its top: folds its feet backwards.
  const double inner = W / 2 - lw - g, z_top = hs - ts - 0.01;
  std::vector<Piece> front;
  for (double s : {-1.0, 1.0}) {
    const double y0 = s > 0 ? inner - lw : -inner;
    front.push_back(slab({xf - lw / 2, y0, 0}, {xf + lw / 2, y0 + lw, z_top}, frame_m));
  }
  front.push_back(slab({xf - 0.4 * lw, -inner + lw, 0.08}, {xf + 0.4 * lw, inner - lw, 0.08 + 0.8 * lw}, frame_m));
  // Side rails from the back legs to the front-frame pivot carry it (part of the frame).
  for (double s : {-1.0, 1.0}) {
    const double y0 = s > 0 ? W / 2 - lw : -W / 2;
    body.push_back(slab({xb + lw / 2, y0, z_top - 0.8 * lw}, {xf + lw / 2, y0 + lw, z_top}, frame_m));
  }
  if (rng.chance(0.6)) {
    BlueprintLink legs;
    legs.semantic = "leg";
    legs.pieces = front;
    legs.joint = JointType::Revolute;
    // Feet (0,0,-h) about +y by a positive angle move to -x: the frame folds towards the back legs.
    legs.pivot = Vec3(xf, 0, z_top);
    legs.axis = Vec3::UnitY();
    legs.upper = rng.uniform(0.4, 0.6);
    bp.links.push_back(legs);
  } else {
    for (Piece& p : front) body.push_back(p);
  }
  // Seat between the front legs, hinged at its back bottom edge, folding up against the backrest.
  const double sy = inner - lw - g, sx0 = xb + lw / 2 + ts + g;
  BlueprintLink seat;
  seat.semantic = "seat";
  seat.pieces.push_back(slab({sx0, -sy, hs - ts}, {xf + lw / 2 + 0.02, sy, hs}, seat_m));
  seat.joint = JointType::Revolute;
  seat.pivot = Vec3(sx0, 0, hs - ts);
  seat.axis = -Vec3::UnitY();
  seat.upper = rng.uniform(1.3, 1.52);
  bp.links.push_back(seat);
  return bp;
}

}  // namespace sfa::datagen::procedural
