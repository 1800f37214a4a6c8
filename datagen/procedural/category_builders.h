// The 17 category builders (one Blueprint per call, natural units, before normalisation). Registered in
// categories.cpp; each category's structure is documented in README.md.
#pragma once
#include "datagen/procedural/blueprint.h"
#include "core/random.h"

namespace sfa::datagen::procedural {

// cabinets.cpp: hollow carcasses with drawers and doors
Blueprint build_storage_furniture(core::Mt19937Rng& rng);
Blueprint build_refrigerator(core::Mt19937Rng& rng);
Blueprint build_safe(core::Mt19937Rng& rng);
Blueprint build_microwave(core::Mt19937Rng& rng);
Blueprint build_dishwasher(core::Mt19937Rng& rng);
// table.cpp
Blueprint build_table(core::Mt19937Rng& rng);
// containers.cpp: open-topped vessels with lids
Blueprint build_box(core::Mt19937Rng& rng);
Blueprint build_trash_can(core::Mt19937Rng& rng);
Blueprint build_kitchen_pot(core::Mt19937Rng& rng);
Blueprint build_kettle(core::Mt19937Rng& rng);
// hand_tools.cpp: two pieces about a pivot, folding blades
Blueprint build_scissors(core::Mt19937Rng& rng);
Blueprint build_pliers(core::Mt19937Rng& rng);
Blueprint build_knife(core::Mt19937Rng& rng);
// hinged_items.cpp
Blueprint build_laptop(core::Mt19937Rng& rng);
Blueprint build_eyeglasses(core::Mt19937Rng& rng);
Blueprint build_lighter(core::Mt19937Rng& rng);
Blueprint build_folding_chair(core::Mt19937Rng& rng);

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
