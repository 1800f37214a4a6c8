// steps.json of `sfa infer` / `sfa demo` (docs/infer.md "Output files"): the episode step by step — hold and push
// (point, direction), what the simulator moved, what perception saw and the step's joint estimate, timings — and
// the final joints of the model.
#pragma once
#include <string>

#include "infer/episode.h"

namespace sfa::infer {

std::string steps_json(const EpisodeResult& result);  // written with core::write_text_atomic

}  // namespace sfa::infer
