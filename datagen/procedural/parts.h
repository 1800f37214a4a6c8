// Reusable parts of the procedural categories: handles, drawers sliding out of a compartment, doors hinged at a
// side or bottom edge, lids hinged at a back edge, and colour palettes. Conventions: object frame Z up, front = +X;
// a compartment is the empty inside of a carcass, given by its inner faces.
#pragma once
#include <string>

#include "datagen/procedural/blueprint.h"
#include "core/random.h"

namespace sfa::datagen::procedural {

// --- colours -----------------------------------------------------------------------------------------------
enum class Palette { Wood, Painted, Appliance, Metal, DarkMetal, Plastic, Glass, Black };
Vec3 random_color(core::Mt19937Rng& rng, Palette palette);

// --- handles -------------------------------------------------------------------------------------------------
enum class HandleStyle { Bar, Knob, Lip };
HandleStyle random_handle_style(core::Mt19937Rng& rng);
// A handle on a surface: `at` on the surface, `normal` its outward unit normal, `along` the handle's long
// direction, `length` the bar length, `thickness` the bar cross-section (a knob is a prism of ~1.5x that radius).
void add_handle(std::vector<Piece>& out, HandleStyle style, const Vec3& at, const Vec3& normal, const Vec3& along,
                double length, double thickness, int material);

// --- drawers and doors in a carcass whose open front is the plane x = front_x --------------------------------
struct Compartment {
  double front_x;       // plane of the carcass front edges
  double back_x;        // inner face of the back wall
  double y0, y1, z0, z1;  // inner faces of the compartment
  double wall;          // carcass wall thickness (an overlay front covers half of it on each side)
};

struct DrawerStyle {
  double front_thickness, box_wall, clearance;
  HandleStyle handle;
  double handle_thickness;
  int front_material, box_material, handle_material;
};
// A drawer: overlay front panel + open-topped box behind it that fits the compartment with `clearance`; it slides
// along +X by up to `travel_fraction` of the box depth (the rest stays in the carcass).
BlueprintLink make_drawer(core::Mt19937Rng& rng, const Compartment& c, const DrawerStyle& s, double travel_fraction);

struct DoorStyle {
  double thickness, gap;
  HandleStyle handle;
  double handle_thickness;
  int panel_material, handle_material;
};
// A door panel [panel_lo, panel_hi] hinged about a vertical axis through (panel_lo.x, hinge_y) on its low-y side
// (`hinge_low_y`) or high-y side. For an overlay door hinge_y is the carcass's outer side face, so the panel
// swings out without entering the carcass at any angle up to pi. Opens by up to `max_angle` radians.
BlueprintLink make_side_door(const Vec3& panel_lo, const Vec3& panel_hi, bool hinge_low_y, double hinge_y,
                             const DoorStyle& s, double max_angle);
// A door hinged about a horizontal (Y) axis at its bottom edge that falls open to the front (dishwasher, oven).
BlueprintLink make_bottom_door(const Vec3& panel_lo, const Vec3& panel_hi, const DoorStyle& s, double max_angle);
// A lid lying on the plane z = panel_lo.z, hinged about a Y axis at its back (low-x) edge, opening upwards.
BlueprintLink make_back_hinged_lid(std::vector<Piece> pieces, double hinge_x, double hinge_z, double max_angle);

}  // namespace sfa::datagen::procedural
