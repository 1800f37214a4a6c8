// Carcass categories: a hollow box open at the front (+X), split into compartments by divider slabs, each closed
// by a drawer (prismatic, +X) or a door (revolute about a vertical edge, or the bottom edge for a dishwasher).
#include <algorithm>
#include <cmath>

#include "datagen/procedural/category_builders.h"
#include "datagen/procedural/parts.h"

namespace sfa::datagen::procedural {
namespace {

struct CarcassMaterials {
  int body = 0, front = 0, handle = 0;
};

DrawerStyle drawer_style(core::Mt19937Rng& rng, const CarcassMaterials& m, double scale) {
  return {rng.uniform(0.015, 0.025) * scale, rng.uniform(0.008, 0.012) * scale, 0.004 * scale, random_handle_style(rng),
          rng.uniform(0.010, 0.016) * scale, m.front, m.body, m.handle};
}
DoorStyle door_style(core::Mt19937Rng& rng, const CarcassMaterials& m, double scale, double thickness) {
  return {thickness, 0.003 * scale, random_handle_style(rng), rng.uniform(0.010, 0.016) * scale, m.front, m.handle};
}

// The overlay panel in front of a compartment, for a door covering it (half the surrounding walls, minus gaps).
void overlay_panel(const Compartment& c, double thickness, double gap, Vec3& lo, Vec3& hi) {
  const double hw = c.wall / 2 - gap;
  lo = Vec3(c.front_x, c.y0 - hw, c.z0 - hw);
  hi = Vec3(c.front_x + thickness, c.y1 + hw, c.z1 + hw);
}

// Four legs under a footprint [x0,x1]x[y0,y1] from z = 0 to `height`.
void add_legs(std::vector<Piece>& out, double x0, double x1, double y0, double y1, double height, double size,
              int material) {
  for (double x : {x0, x1 - size})
    for (double y : {y0, y1 - size}) out.push_back(slab({x, y, 0}, {x + size, y + size, height}, material));
}

// Shelf (fixed) across a compartment at height fraction f, set back from the front by `setback`.
void add_shelf(std::vector<Piece>& out, const Compartment& c, double f, double thickness, double setback, int m) {
  const double z = c.z0 + f * (c.z1 - c.z0);
  out.push_back(slab({c.back_x, c.y0, z - thickness / 2}, {c.front_x - setback, c.y1, z + thickness / 2}, m));
}

}  // namespace

Blueprint build_storage_furniture(core::Mt19937Rng& rng) {
  Blueprint bp = new_blueprint("StorageFurniture", "furniture_body", "heavy");
  const double W = rng.uniform(0.5, 1.3), D = rng.uniform(0.35, 0.6), H = rng.uniform(0.45, 1.6);
  const double t = rng.uniform(0.015, 0.03);
  const bool wood = rng.chance(0.5);
  CarcassMaterials m;
  m.body = bp.add_material("body", random_color(rng, wood ? Palette::Wood : Palette::Painted));
  m.handle = bp.add_material("handle", random_color(rng, rng.chance(0.7) ? Palette::Metal : Palette::Black));
  m.front = rng.chance(0.6) ? m.body : bp.add_material("front", random_color(rng, wood ? Palette::Painted : Palette::Wood));
  std::vector<Piece>& body = bp.body().pieces;
  const bool legs = rng.chance(0.4);
  const double base_h = legs ? rng.uniform(0.08, 0.18) : rng.uniform(0.0, 0.08);
  const double z_bottom = base_h;
  add_open_box(body, {-D / 2, -W / 2, z_bottom}, {D / 2, W / 2, z_bottom + H}, t, Face::PosX, m.body);
  if (legs)
    add_legs(body, -D / 2 + 0.01, D / 2 - 0.01, -W / 2 + 0.01, W / 2 - 0.01, base_h, rng.uniform(0.03, 0.05), m.body);
  else if (base_h > 0.02)  // recessed plinth
    body.push_back(slab({-D / 2 + 0.01, -W / 2 + 0.01, 0}, {D / 2 - 0.04, W / 2 - 0.01, base_h}, m.body));

  // Rows bottom to top; each is a drawer row (1-2 columns) or a door row (single or double door).
  const double inner = H - 2 * t;
  const int max_rows = std::max(1, std::min(4, (int)(inner / 0.12)));
  int budget = rng.uniform_int(1, 5);
  struct Row { bool drawer; int columns; double weight; };
  std::vector<Row> rows;
  while (budget > 0 && (int)rows.size() < max_rows) {
    Row r;
    r.drawer = rng.chance(0.55);
    r.columns = (budget >= 2 && W > (r.drawer ? 0.75 : 0.6) && rng.chance(0.5)) ? 2 : 1;
    r.weight = rng.uniform(0.7, 1.3) * (r.drawer ? 1.0 : 2.2);
    budget -= r.columns;
    rows.push_back(r);
  }
  double total_weight = 0;
  for (const Row& r : rows) total_weight += r.weight;
  const double usable = inner - t * (rows.size() - 1);
  const DrawerStyle ds = drawer_style(rng, m, 1.0);
  const double door_t = rng.uniform(0.015, 0.025);
  const DoorStyle dstyle = door_style(rng, m, 1.0, door_t);
  const double travel = rng.uniform(0.6, 0.85), door_angle = rng.uniform(1.4, 2.0);
  double z = z_bottom + t;
  for (size_t i = 0; i < rows.size(); ++i) {
    const double h = usable * rows[i].weight / total_weight;
    Compartment c{D / 2, -D / 2 + t, -W / 2 + t, W / 2 - t, z, z + h, t};
    if (i + 1 < rows.size())  // divider above this row
      body.push_back(slab({-D / 2 + t, -W / 2 + t, z + h}, {D / 2, W / 2 - t, z + h + t}, m.body));
    if (rows[i].drawer) {
      if (rows[i].columns == 2) {
        body.push_back(slab({-D / 2 + t, -t / 2, z}, {D / 2, t / 2, z + h}, m.body));
        Compartment left = c, right = c;
        left.y1 = -t / 2;
        right.y0 = t / 2;
        bp.links.push_back(make_drawer(rng, left, ds, travel));
        bp.links.push_back(make_drawer(rng, right, ds, travel));
      } else {
        bp.links.push_back(make_drawer(rng, c, ds, travel));
      }
    } else {
      if (rng.chance(0.6)) add_shelf(body, c, rng.chance(0.5) ? 0.3 : 0.7, t, 0.02, m.body);
      Vec3 lo, hi;
      overlay_panel(c, door_t, dstyle.gap, lo, hi);
      if (rows[i].columns == 2) {
        Vec3 lhi = hi, rlo = lo;
        lhi.y() = -dstyle.gap / 2;
        rlo.y() = dstyle.gap / 2;
        bp.links.push_back(make_side_door(lo, lhi, true, -W / 2, dstyle, door_angle));
        bp.links.push_back(make_side_door(rlo, hi, false, W / 2, dstyle, door_angle));
      } else {
        const bool low = rng.chance(0.5);
        bp.links.push_back(make_side_door(lo, hi, low, low ? -W / 2 : W / 2, dstyle, door_angle));
      }
    }
    z += h + t;
  }
  return bp;
}

Blueprint build_refrigerator(core::Mt19937Rng& rng) {
  Blueprint bp = new_blueprint("Refrigerator", "refrigerator_body", "heavy");
  const double W = rng.uniform(0.55, 0.95), D = rng.uniform(0.55, 0.75), H = rng.uniform(1.2, 1.9);
  const double t = rng.uniform(0.03, 0.05), feet = rng.uniform(0.02, 0.05);
  CarcassMaterials m;
  m.body = m.front = bp.add_material("shell", random_color(rng, Palette::Appliance));
  m.handle = bp.add_material("handle", random_color(rng, rng.chance(0.5) ? Palette::Metal : Palette::DarkMetal));
  const int inside = bp.add_material("inside", Vec3(0.9, 0.9, 0.92));
  std::vector<Piece>& body = bp.body().pieces;
  add_open_box(body, {-D / 2, -W / 2, feet}, {D / 2, W / 2, feet + H}, t, Face::PosX, m.body);
  add_legs(body, -D / 2 + 0.02, D / 2 - 0.02, -W / 2 + 0.02, W / 2 - 0.02, feet, 0.04, m.body);
  enum Layout { Single, TopFreezer, BottomDrawer, SideBySide, French };
  std::vector<Layout> layouts = {Single, TopFreezer, BottomDrawer};
  if (W >= 0.7) { layouts.push_back(SideBySide); layouts.push_back(French); }
  const Layout layout = rng.pick(layouts);
  const double door_t = rng.uniform(0.04, 0.07), angle = rng.uniform(1.4, 1.9);
  const DoorStyle ds = door_style(rng, m, 1.0, door_t);
  DrawerStyle drs = drawer_style(rng, m, 1.0);
  drs.front_thickness = door_t;
  drs.box_material = inside;
  const bool hinge_low = rng.chance(0.5);
  const Compartment whole{D / 2, -D / 2 + t, -W / 2 + t, W / 2 - t, feet + t, feet + H - t, t};
  auto door_for = [&](const Compartment& c, bool low, double y_cut_lo, double y_cut_hi) {
    Vec3 lo, hi;
    overlay_panel(c, door_t, ds.gap, lo, hi);
    lo.y() = std::max(lo.y(), y_cut_lo);
    hi.y() = std::min(hi.y(), y_cut_hi);
    bp.links.push_back(make_side_door(lo, hi, low, low ? -W / 2 : W / 2, ds, angle));
  };
  auto shelves = [&](const Compartment& c) {
    for (double f : {0.28, 0.62}) add_shelf(body, c, f, 0.012, 0.04, inside);
  };
  if (layout == Single) {
    shelves(whole);
    door_for(whole, hinge_low, -1e9, 1e9);
  } else if (layout == SideBySide) {
    const double yd = W * rng.uniform(-0.1, 0.05);
    body.push_back(slab({-D / 2 + t, yd - t / 2, whole.z0}, {D / 2, yd + t / 2, whole.z1}, m.body));
    Compartment left = whole, right = whole;
    left.y1 = yd - t / 2;
    right.y0 = yd + t / 2;
    shelves(left);
    shelves(right);
    door_for(left, true, -1e9, 1e9);
    door_for(right, false, -1e9, 1e9);
  } else {
    const double f = layout == TopFreezer ? rng.uniform(0.62, 0.72) : rng.uniform(0.25, 0.35);
    const double zd = whole.z0 + f * (whole.z1 - whole.z0);
    body.push_back(slab({-D / 2 + t, -W / 2 + t, zd - t / 2}, {D / 2, W / 2 - t, zd + t / 2}, m.body));
    Compartment lower = whole, upper = whole;
    lower.z1 = zd - t / 2;
    upper.z0 = zd + t / 2;
    if (layout == TopFreezer) {
      shelves(lower);
      door_for(lower, hinge_low, -1e9, 1e9);
      door_for(upper, hinge_low, -1e9, 1e9);
    } else {
      bp.links.push_back(make_drawer(rng, lower, drs, rng.uniform(0.55, 0.75)));
      shelves(upper);
      if (layout == French) {
        door_for(upper, true, -1e9, -ds.gap / 2);
        door_for(upper, false, ds.gap / 2, 1e9);
      } else {
        door_for(upper, hinge_low, -1e9, 1e9);
      }
    }
  }
  for (size_t i = 1; i < bp.links.size(); ++i)
    if (bp.links[i].semantic == "drawer") bp.links[i].semantic = "freezer_drawer";
  return bp;
}

Blueprint build_safe(core::Mt19937Rng& rng) {
  Blueprint bp = new_blueprint("Safe", "safe_body", "heavy");
  const double W = rng.uniform(0.35, 0.6), D = rng.uniform(0.35, 0.55), H = rng.uniform(0.35, 0.7);
  const double t = rng.uniform(0.035, 0.06);
  const int shell = bp.add_material("shell", random_color(rng, rng.chance(0.6) ? Palette::DarkMetal : Palette::Painted));
  const int metal = bp.add_material("metal", random_color(rng, Palette::Metal));
  std::vector<Piece>& body = bp.body().pieces;
  add_open_box(body, {-D / 2, -W / 2, 0}, {D / 2, W / 2, H}, t, Face::PosX, shell);
  const Compartment whole{D / 2, -D / 2 + t, -W / 2 + t, W / 2 - t, t, H - t, t};
  std::vector<Compartment> parts;
  if (H > 0.5 && rng.chance(0.35)) {
    const double zd = whole.z0 + rng.uniform(0.4, 0.6) * (whole.z1 - whole.z0);
    body.push_back(slab({-D / 2 + t, -W / 2 + t, zd - t / 2}, {D / 2, W / 2 - t, zd + t / 2}, shell));
    Compartment lower = whole, upper = whole;
    lower.z1 = zd - t / 2;
    upper.z0 = zd + t / 2;
    parts = {lower, upper};
  } else {
    add_shelf(body, whole, 0.33, 0.01, 0.1, shell);
    parts = {whole};
  }
  const bool hinge_low = rng.chance(0.5);
  const double door_t = rng.uniform(0.04, 0.07), angle = rng.uniform(1.5, 2.0), gap = 0.003;
  for (const Compartment& c : parts) {
    // Inset door, flush with the front, hinged at its front edge. Its back corner at the free edge swings through
    // a radius hypot(width, thickness), so the gap on that side is width - that radius plus a margin.
    const double width = c.y1 - c.y0 - 2 * gap;
    const double free_gap = gap + std::hypot(width, door_t) - width + 0.002;
    const Vec3 lo(D / 2 - door_t, c.y0 + (hinge_low ? gap : free_gap), c.z0 + gap);
    const Vec3 hi(D / 2, c.y1 - (hinge_low ? free_gap : gap), c.z1 - gap);
    DoorStyle ds{door_t, gap, rng.chance(0.5) ? HandleStyle::Bar : HandleStyle::Knob, 0.015, shell, metal};
    BlueprintLink door = make_side_door(lo, hi, hinge_low, hinge_low ? lo.y() : hi.y(), ds, angle);
    door.pivot.x() = D / 2;
    const Vec3 dial_at(D / 2, (lo.y() + hi.y()) / 2 + (hinge_low ? -1 : 1) * 0.1 * (hi.y() - lo.y()),
                       (lo.z() + hi.z()) / 2);
    const double r = std::min(0.04, 0.2 * (hi.z() - lo.z()));
    door.pieces.push_back(prism_piece(dial_at + Vec3(0.01, 0, 0), Vec3::UnitX(), r, 0.02, 12, metal));
    bp.links.push_back(door);
  }
  return bp;
}

Blueprint build_microwave(core::Mt19937Rng& rng) {
  Blueprint bp = new_blueprint("Microwave", "microwave_body", "heavy");
  const double W = rng.uniform(0.42, 0.62), D = rng.uniform(0.3, 0.42), H = rng.uniform(0.24, 0.36);
  const double t = rng.uniform(0.01, 0.02), feet = 0.01;
  const int shell = bp.add_material("shell", random_color(rng, Palette::Appliance));
  const int panel = bp.add_material("panel", random_color(rng, rng.chance(0.5) ? Palette::Black : Palette::Appliance));
  const int glass = bp.add_material("glass", random_color(rng, Palette::Glass));
  const int handle = bp.add_material("handle", random_color(rng, Palette::Metal));
  const int inside = bp.add_material("inside", Vec3(0.85, 0.85, 0.8));
  std::vector<Piece>& body = bp.body().pieces;
  add_open_box(body, {-D / 2, -W / 2, feet}, {D / 2, W / 2, feet + H}, t, Face::PosX, shell);
  add_legs(body, -D / 2 + 0.02, D / 2 - 0.02, -W / 2 + 0.02, W / 2 - 0.02, feet, 0.03, shell);
  // Control panel on the right: a divider wall and a front plate with buttons.
  const double pw = W * rng.uniform(0.2, 0.3), yp = W / 2 - t - pw;
  body.push_back(slab({-D / 2 + t, yp - t / 2, feet + t}, {D / 2, yp + t / 2, feet + H - t}, inside));
  body.push_back(slab({D / 2 - t, yp + t / 2, feet + t}, {D / 2, W / 2 - t, feet + H - t}, panel));
  const int buttons = rng.uniform_int(2, 6);
  for (int b = 0; b < buttons; ++b) {
    const double zb = feet + H - t - (b + 1) * (H - 2 * t) / (buttons + 1);
    body.push_back(slab({D / 2, yp + 0.2 * pw, zb - 0.008}, {D / 2 + 0.004, W / 2 - t - 0.2 * pw, zb + 0.008}, handle));
  }
  const Compartment cavity{D / 2, -D / 2 + t, -W / 2 + t, yp - t / 2, feet + t, feet + H - t, t};
  body.push_back(prism_piece({-0.02, (cavity.y0 + cavity.y1) / 2, cavity.z0 + 0.004}, Vec3::UnitZ(),
                             0.35 * std::min(D - 2 * t, cavity.y1 - cavity.y0), 0.008, 12, glass));
  const double door_t = rng.uniform(0.02, 0.035);
  const Vec3 lo(D / 2, -W / 2 + 0.003, feet + 0.003), hi(D / 2 + door_t, yp, feet + H - 0.003);
  DoorStyle ds{door_t, 0.003, rng.chance(0.6) ? HandleStyle::Bar : HandleStyle::Lip, 0.012, shell, handle};
  BlueprintLink door = make_side_door(lo, hi, true, -W / 2, ds, rng.uniform(1.4, 1.9));
  const double dw = hi.y() - lo.y(), dh = hi.z() - lo.z();
  door.pieces.push_back(slab({hi.x(), lo.y() + 0.08 * dw, lo.z() + 0.15 * dh},
                             {hi.x() + 0.002, hi.y() - 0.28 * dw, hi.z() - 0.15 * dh}, glass));
  bp.links.push_back(door);
  return bp;
}

Blueprint build_dishwasher(core::Mt19937Rng& rng) {
  Blueprint bp = new_blueprint("Dishwasher", "dishwasher_body", "heavy");
  const bool countertop = rng.chance(0.2);
  const double W = countertop ? rng.uniform(0.42, 0.55) : rng.uniform(0.45, 0.6);
  const double D = countertop ? rng.uniform(0.45, 0.55) : rng.uniform(0.55, 0.65);
  const double H = countertop ? rng.uniform(0.42, 0.5) : rng.uniform(0.8, 0.88);
  const double t = rng.uniform(0.015, 0.025), kick = countertop ? 0.02 : rng.uniform(0.08, 0.12);
  const int shell = bp.add_material("shell", random_color(rng, Palette::Appliance));
  const int inside = bp.add_material("tub", random_color(rng, Palette::Metal));
  const int rack = bp.add_material("rack", random_color(rng, rng.chance(0.5) ? Palette::DarkMetal : Palette::Appliance));
  const int handle = bp.add_material("handle", random_color(rng, Palette::Metal));
  std::vector<Piece>& body = bp.body().pieces;
  add_open_box(body, {-D / 2, -W / 2, kick}, {D / 2, W / 2, kick + H}, t, Face::PosX, inside);
  body.push_back(slab({-D / 2, -W / 2, 0}, {D / 2 - 0.04, W / 2, kick}, shell));  // plinth / kick plate
  const double door_t = rng.uniform(0.03, 0.05);
  const Vec3 lo(D / 2, -W / 2 + 0.003, kick + 0.003), hi(D / 2 + door_t, W / 2 - 0.003, kick + H - 0.003);
  DoorStyle ds{door_t, 0.003, rng.chance(0.5) ? HandleStyle::Bar : HandleStyle::Lip, 0.012, shell, handle};
  bp.links.push_back(make_bottom_door(lo, hi, ds, rng.uniform(1.45, 1.57)));
  // Racks: low open baskets sliding out along +X (they pass where the closed door is: independent joints, as in
  // PartNet-Mobility dishwashers).
  const Compartment tub{D / 2, -D / 2 + t, -W / 2 + t, W / 2 - t, kick + t, kick + H - t, t};
  const int racks = countertop ? 1 : rng.uniform_int(1, 2);
  const double inner_h = tub.z1 - tub.z0;
  for (int r = 0; r < racks; ++r) {
    const double z0 = tub.z0 + (r == 0 ? 0.08 : 0.55) * inner_h, z1 = z0 + rng.uniform(0.15, 0.22) * inner_h;
    BlueprintLink l;
    l.semantic = "rack";
    const Vec3 rlo(tub.back_x + 0.02, tub.y0 + 0.01, z0), rhi(tub.front_x - 0.01, tub.y1 - 0.01, z1);
    add_open_box(l.pieces, rlo, rhi, 0.006, Face::PosZ, rack);
    l.joint = JointType::Prismatic;
    l.axis = Vec3::UnitX();
    l.pivot = (rlo + rhi) / 2;
    l.upper = rng.uniform(0.55, 0.8) * (rhi.x() - rlo.x());
    bp.links.push_back(l);
  }
  return bp;
}

}  // namespace sfa::datagen::procedural
