// The 17 category builders (one Blueprint per call, natural units, before normalisation). Registered in
// categories.cpp; each category's structure is documented in README.md.
#pragma once
#include "datagen/procedural/blueprint.h"
#include "datagen/procedural/random.h"

namespace sfa::datagen::procedural {

// cabinets.cpp: hollow carcasses with drawers and doors
Blueprint build_storage_furniture(Rng& rng);
Blueprint build_refrigerator(Rng& rng);
Blueprint build_safe(Rng& rng);
Blueprint build_microwave(Rng& rng);
Blueprint build_dishwasher(Rng& rng);
// table.cpp
Blueprint build_table(Rng& rng);
// containers.cpp: open-topped vessels with lids
Blueprint build_box(Rng& rng);
Blueprint build_trash_can(Rng& rng);
Blueprint build_kitchen_pot(Rng& rng);
Blueprint build_kettle(Rng& rng);
// hand_tools.cpp: two pieces about a pivot, folding blades
Blueprint build_scissors(Rng& rng);
Blueprint build_pliers(Rng& rng);
Blueprint build_knife(Rng& rng);
// hinged_items.cpp
Blueprint build_laptop(Rng& rng);
Blueprint build_eyeglasses(Rng& rng);
Blueprint build_lighter(Rng& rng);
Blueprint build_folding_chair(Rng& rng);

// A Blueprint with the body link in place.
inline Blueprint new_blueprint(const std::string& category, const std::string& body_semantic, const char* body_kind) {
  Blueprint bp;
  bp.category = category;
  bp.body_semantic = body_semantic;
  bp.body_kind = body_kind;
  bp.links.emplace_back();
  bp.links[0].semantic = body_semantic;
  return bp;
}

}  // namespace sfa::datagen::procedural
