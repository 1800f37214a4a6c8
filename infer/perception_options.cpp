#include "infer/perception_options.h"

#include <CLI/CLI.hpp>

namespace sfa::infer {

PerceptionOptions::PerceptionOptions() {
  const PipelineConfig defaults;
  joint_readout = joint_readout_name(defaults.perception.joint_readout);
  moved_part = moved_part_name(defaults.perception.moved_part);
  history_update = history_update_name(defaults.perception);
  same_hinge = same_hinge_name(defaults.merge_same_hinge);
  joint_fusion = joint_fusion_name(defaults.consensus_joint);
}

void PerceptionOptions::apply(PipelineConfig& pipeline) const {
  pipeline.perception.joint_readout = parse_joint_readout(joint_readout);
  pipeline.perception.moved_part = parse_moved_part(moved_part);
  set_history_update(pipeline.perception, history_update);
  pipeline.merge_same_hinge = parse_same_hinge(same_hinge);
  pipeline.consensus_joint = parse_joint_fusion(joint_fusion);
}

std::string PerceptionOptions::command_line() const {
  return " --joint-readout " + joint_readout + " --moved-part " + moved_part + " --history-update " +
         history_update + " --same-hinge " + same_hinge + " --joint-fusion " + joint_fusion;
}

void add_perception_options(CLI::App& cmd, PerceptionOptions& o) {
  cmd.add_option("--joint-readout", o.joint_readout,
                 "net (the paper: JointNet read back over the moved part) | geometric (the moved surface's rigid "
                 "motion) | hybrid (the net's type, the motion's axis) | fit (hybrid, or the net's hinge where its "
                 "motion explains the change better, and a large turn that a slide explains as well read as a "
                 "slide; docs/infer.md)")
      ->capture_default_str();
  cmd.add_option("--moved-part", o.moved_part,
                 "which part moved: net (the aggregation net's label, the paper) | vacated (a new label when the "
                 "net's part stayed) | carried (first the known part that left, then vacated; docs/infer.md)")
      ->capture_default_str();
  cmd.add_option("--history-update", o.history_update,
                 "how H_t is made: net (the aggregation net's output every step, the paper) | carry (H_{t-1} kept "
                 "when nothing moved, the moved part's voxels carried along its joint) | geometric (carry, and the "
                 "known parts that did not move keep their labels; docs/infer.md)")
      ->capture_default_str();
  cmd.add_option("--same-hinge", o.same_hinge,
                 "a new part turning about a known part's hinge and touching it: merge (it is that part moved "
                 "again) | split (a part of its own, the paper; docs/infer.md)")
      ->capture_default_str();
  cmd.add_option("--joint-fusion", o.joint_fusion,
                 "a part's final joint: consensus (the step reading that explains all its moves best) | median "
                 "(of the step readings, the paper; docs/infer.md)")
      ->capture_default_str();
}

}  // namespace sfa::infer
