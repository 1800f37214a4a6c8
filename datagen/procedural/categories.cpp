#include "datagen/procedural/categories.h"

#include <stdexcept>

#include "datagen/procedural/category_builders.h"
#include "datagen/procedural/fit.h"
#include "datagen/procedural/writer.h"

namespace sfa::datagen::procedural {

const std::vector<CategoryInfo>& categories() {
  using J = JointType;
  static const std::vector<CategoryInfo> all = {
      {"StorageFurniture", Split::Train, {{"drawer", J::Prismatic}, {"door", J::Revolute}}, 1, 5,
       "carcass split into rows; drawers slide (prismatic), doors hinge at a side edge (revolute)",
       build_storage_furniture},
      {"Scissors", Split::Train, {{"blade", J::Revolute}}, 1, 1, "two blades crossing at a pivot (revolute)",
       build_scissors},
      {"FoldingChair", Split::Train, {{"seat", J::Revolute}, {"leg", J::Revolute}}, 1, 2,
       "seat folds up about its back edge, front leg frame folds back (revolute)", build_folding_chair},
      {"KitchenPot", Split::Train, {{"lid", J::Prismatic}}, 1, 1, "round pot, lid lifted off (prismatic)",
       build_kitchen_pot},
      {"Refrigerator", Split::Train, {{"door", J::Revolute}, {"freezer_drawer", J::Prismatic}}, 1, 3,
       "doors hinged at a side edge (revolute), optional freezer drawer (prismatic)", build_refrigerator},
      {"Safe", Split::Train, {{"door", J::Revolute}}, 1, 2, "thick-walled box, 1-2 inset doors (revolute)",
       build_safe},
      {"Knife", Split::Train, {{"blade", J::Revolute}}, 1, 2, "folding knife, 1-2 blades fold out of the handle (revolute)",
       build_knife},
      {"TrashCan", Split::Train, {{"lid", J::Revolute}, {"pedal", J::Revolute}}, 1, 3,
       "square or round can; lid hinged at the back or two half lids at the sides; optional pedal (revolute)", build_trash_can},
      {"Laptop", Split::Train, {{"screen", J::Revolute}}, 1, 1, "screen hinged at the back edge of the base (revolute)",
       build_laptop},
      {"Box", Split::Train, {{"lid", J::Revolute}, {"flap", J::Revolute}, {"drawer", J::Prismatic}}, 1, 3,
       "lid hinged at the back or two flaps (revolute), chests with drawers (prismatic)", build_box},
      {"Dishwasher", Split::Unseen, {{"door", J::Revolute}, {"rack", J::Prismatic}}, 2, 3,
       "door hinged at the bottom edge (revolute), 1-2 sliding racks (prismatic)", build_dishwasher},
      {"Kettle", Split::Unseen, {{"lid", J::Revolute}, {"lid", J::Prismatic}, {"handle", J::Revolute}}, 1, 2,
       "electric: lid hinged at the back (revolute); stovetop: lid lifted off (prismatic) + folding bail (revolute)",
       build_kettle},
      {"Eyeglasses", Split::Unseen, {{"temple", J::Revolute}}, 2, 2, "two temples fold behind the lenses (revolute)",
       build_eyeglasses},
      {"Lighter", Split::Unseen, {{"lid", J::Revolute}}, 1, 1, "flip-top cap hinged on the back top edge (revolute)",
       build_lighter},
      {"Microwave", Split::Unseen, {{"door", J::Revolute}}, 1, 1, "door hinged at the left edge (revolute)",
       build_microwave},
      {"Pliers", Split::Unseen, {{"leg", J::Revolute}}, 1, 1, "two jaws/handles about a pivot (revolute)",
       build_pliers},
      {"Table", Split::Unseen, {{"drawer", J::Prismatic}}, 1, 4, "top on four legs, 1-4 drawers under it (prismatic)",
       build_table},
  };
  return all;
}

const char* split_name(Split s) { return s == Split::Train ? "train" : "unseen"; }

const CategoryInfo& find_category(const std::string& name) {
  std::string known;
  for (const CategoryInfo& c : categories()) {
    if (c.name == name) return c;
    known += (known.empty() ? "" : ", ") + c.name;
  }
  throw std::invalid_argument("unknown object category '" + name + "' (known: " + known + ")");
}

std::vector<const CategoryInfo*> categories_of_split(const std::string& split) {
  if (split != "train" && split != "unseen" && split != "all")
    throw std::invalid_argument("unknown split '" + split + "' (expected train, unseen or all)");
  std::vector<const CategoryInfo*> out;
  for (const CategoryInfo& c : categories())
    if (split == "all" || split == split_name(c.split)) out.push_back(&c);
  return out;
}

Blueprint generate_blueprint(const std::string& category, uint64_t seed) {
  const CategoryInfo& info = find_category(category);
  core::Mt19937Rng rng(core::named_seed(info.name, seed));
  // Some random proportions cannot move a part visibly inside the grid box (a lid as long as a tall can is high):
  // such draws are rejected and the builder draws again from the same stream, so the result stays deterministic.
  constexpr int kMaxDraws = 50;
  std::string last_error;
  for (int draw = 0; draw < kMaxDraws; ++draw) {
    Blueprint bp = info.build(rng);
    bp.seed = seed;
    normalise_into_cube(bp);
    try {
      fit_limits_into_box(bp, kReach);
      return bp;
    } catch (const std::runtime_error& e) {
      last_error = e.what();
    }
  }
  throw std::logic_error("procedural " + info.name + " seed " + std::to_string(seed) + ": no valid object in " +
                         std::to_string(kMaxDraws) + " draws; last: " + last_error);
}

std::filesystem::path generate_object(const std::string& category, uint64_t seed, const std::filesystem::path& out,
                                      bool overwrite) {
  return write_object_folder(generate_blueprint(category, seed), out, overwrite);
}

}  // namespace sfa::datagen::procedural
