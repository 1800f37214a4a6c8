// The perception and pipeline options `sfa infer` and `sfa eval` share (--joint-readout, --moved-part,
// --history-update, --same-hinge, --joint-fusion; docs/infer.md): declared once, as the names they parse from.
#pragma once
#include <string>

#include "infer/pipeline.h"

namespace CLI { class App; }

namespace sfa::infer {

struct PerceptionOptions {
  std::string joint_readout, moved_part, history_update, same_hinge, joint_fusion;
  PerceptionOptions();  // the defaults of LearnedPerceptionConfig and PipelineConfig

  // Sets these choices on `pipeline`; throws std::invalid_argument on an unknown name.
  void apply(PipelineConfig& pipeline) const;
  // " --joint-readout R --moved-part M ..." as given, for a report's command line.
  std::string command_line() const;
};

// Adds the five options to `cmd`, writing into `options` (which must outlive the command's parse).
void add_perception_options(CLI::App& cmd, PerceptionOptions& options);

}  // namespace sfa::infer
