// Table with drawers: top slab on four legs, a hollow drawer housing hung under the top at the front (open at
// the front, its top is the table top), 1-4 drawers side by side sliding out along +X.
#include <algorithm>

#include "datagen/procedural/category_builders.h"
#include "datagen/procedural/parts.h"

namespace sfa::datagen::procedural {

Blueprint build_table(core::Mt19937Rng& rng) {
  Blueprint bp = new_blueprint("Table", "table_body", "heavy");
  const double W = rng.uniform(0.8, 1.6), D = rng.uniform(0.5, 0.9), H = rng.uniform(0.6, 0.8);
  const double top_t = rng.uniform(0.025, 0.05), leg = rng.uniform(0.04, 0.07), inset = rng.uniform(0.0, 0.04);
  const bool wood = rng.chance(0.7);
  const int body_m = bp.add_material("wood", random_color(rng, wood ? Palette::Wood : Palette::Painted));
  const int front_m = rng.chance(0.7) ? body_m : bp.add_material("front", random_color(rng, Palette::Painted));
  const int handle_m = bp.add_material("handle", random_color(rng, rng.chance(0.6) ? Palette::Metal : Palette::Black));
  std::vector<Piece>& body = bp.body().pieces;
  const double under = H - top_t;
  body.push_back(slab({-D / 2, -W / 2, under}, {D / 2, W / 2, H}, body_m));
  for (double x : {-D / 2 + inset, D / 2 - inset - leg})
    for (double y : {-W / 2 + inset, W / 2 - inset - leg})
      body.push_back(slab({x, y, 0}, {x + leg, y + leg, under}, body_m));
  // Drawer housing between the legs.
  const double wall = 0.012, clear = 0.01;
  const double hy0 = -W / 2 + inset + leg + clear, hy1 = W / 2 - inset - leg - clear;
  const double front_x = D / 2 - inset, depth = (D - 2 * inset) * rng.uniform(0.6, 0.9);
  const double hh = rng.uniform(0.1, 0.16), hz0 = under - hh;
  const double back_x = front_x - depth;
  body.push_back(slab({back_x, hy0, hz0}, {front_x, hy1, hz0 + wall}, body_m));             // bottom
  body.push_back(slab({back_x, hy0, hz0 + wall}, {back_x + wall, hy1, under}, body_m));      // back
  body.push_back(slab({back_x + wall, hy0, hz0 + wall}, {front_x, hy0 + wall, under}, body_m));  // sides
  body.push_back(slab({back_x + wall, hy1 - wall, hz0 + wall}, {front_x, hy1, under}, body_m));
  // Back apron between the back legs.
  body.push_back(slab({-D / 2 + inset, -W / 2 + inset + leg, under - hh * 0.8},
                      {-D / 2 + inset + 0.02, W / 2 - inset - leg, under}, body_m));
  const int max_drawers = std::max(1, std::min(4, (int)((hy1 - hy0) / 0.28)));
  const int n = rng.uniform_int(1, max_drawers);
  const double cw = (hy1 - hy0 - 2 * wall - (n - 1) * wall) / n;
  DrawerStyle ds{rng.uniform(0.015, 0.022), 0.008, 0.003, random_handle_style(rng), rng.uniform(0.01, 0.014),
                 front_m, body_m, handle_m};
  const double travel = rng.uniform(0.6, 0.85);
  double y = hy0 + wall;
  for (int i = 0; i < n; ++i) {
    if (i > 0) {
      body.push_back(slab({back_x + wall, y, hz0 + wall}, {front_x, y + wall, under}, body_m));
      y += wall;
    }
    // The compartment's top face is taken one wall below the table top so the overlay front stays under it.
    const Compartment c{front_x, back_x + wall, y, y + cw, hz0 + wall, under - wall, wall};
    bp.links.push_back(make_drawer(rng, c, ds, travel));
    y += cw;
  }
  return bp;
}

}  // namespace sfa::datagen::procedural
