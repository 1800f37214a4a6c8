#include "infer/infer_job.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/text_file.h"
#include "datagen/objects/load_object.h"
#include "datagen/procedural/categories.h"
#include "infer/default_config.h"
#include "infer/metrics.h"
#include "infer/recorded_clouds.h"
#include "infer/result_image.h"
#include "infer/steps_json.h"
#include "infer/urdf_export.h"

namespace sfa::infer {
namespace {

const char* type_name(int t) { return t == kPrismatic ? "prismatic" : "revolute"; }

void print_model(const ArticulatedModel& m) {
  std::printf("model: %zu parts\n", m.parts.size());
  for (const ModelPart& p : m.parts) {
    std::printf("  %-8s %6zu triangles", p.name.c_str(), p.mesh.triangles.size());
    if (p.has_joint) {
      const PartJoint& j = p.joint;
      std::printf("  %-9s axis (%+.3f %+.3f %+.3f) pivot (%+.3f %+.3f %+.3f) range [%+.3f, %+.3f] from %d estimate%s",
                  type_name(j.type), j.axis.x(), j.axis.y(), j.axis.z(), j.pivot.x(), j.pivot.y(), j.pivot.z(),
                  j.observed_lower, j.observed_upper, j.num_estimates, j.num_estimates == 1 ? "" : "s");
    }
    std::printf("\n");
  }
}

// result.png: per step the cloud before the action, coloured by the labels the history gives its points after it.
std::vector<ResultPanelStep> result_panels(const EpisodeResult& r, const models::VoxelGrid& grid) {
  std::vector<ResultPanelStep> panels;
  const int64_t v = grid.resolution;
  const double size = grid.voxel_size();
  for (size_t i = 0; i < r.steps.size() && i + 1 < r.step_points.size(); ++i) {
    const StepRecord& s = r.steps[i];
    ResultPanelStep p;
    // The cloud after the step with the history after the step (a moved part where it went, in its new label);
    // the hold and the push where they were made, on the cloud before.
    p.points = r.step_points[i + 1];
    const std::vector<int32_t>& labels = r.step_predicted_labels[i + 1];
    const size_t n = p.points.size() / 9;
    p.labels.assign(n, 0);
    for (size_t k = 0; k < n; ++k) {
      int64_t idx[3];
      bool inside = true;
      for (int a = 0; a < 3; ++a) {
        idx[a] = static_cast<int64_t>(std::floor((p.points[9 * k + a] - grid.min[a]) / size));
        inside = inside && idx[a] >= 0 && idx[a] < v;
      }
      if (inside) p.labels[k] = labels[(idx[0] * v + idx[1]) * v + idx[2]];
    }
    const bool has_action = r.policy != "recorded";
    p.hold_point = s.hold_point;
    p.push_point = s.push_point;
    p.push_direction = has_action ? s.push_direction : Eigen::Vector3f::Zero();
    p.title = "step " + std::to_string(s.t) + ": " +
              (s.part_label >= 2 ? "part " + std::to_string(s.part_label) + " " + type_name(s.joint_type)
                                 : (s.perceived_motion ? "motion, no part" : "nothing moved"));
    panels.push_back(std::move(p));
  }
  return panels;
}

// The scores of SPEC §6 against the simulated object's ground truth (the code `sfa eval` uses).
void print_score(const EpisodeResult& r) {
  const EpisodeScore s = score_episode(r);
  std::printf("score: part IoU %.3f (mean over %zu GT parts), optimal actions %d/%d\n", s.mean_part_iou, s.parts.size(),
              s.optimal_steps, s.steps);
  for (const PartScore& p : s.parts) {
    std::printf("  GT part %d %-9s matched %-3s IoU %.3f", p.truth_id,
                p.truth_type < 0 ? "base" : type_name(p.truth_type),
                p.predicted_label >= 1 ? std::to_string(p.predicted_label).c_str() : "-", p.iou);
    if (std::isfinite(p.chamfer)) std::printf("  chamfer %.2f", p.chamfer);
    if (p.truth_type >= 0) {
      if (!p.joint_found) {
        std::printf("  joint not found");
      } else {
        std::printf("  type %s  axis %.1f deg", p.type_correct ? "ok" : "WRONG", p.axis_angle_deg);
        if (std::isfinite(p.axis_position_error)) std::printf("  position %.3f", p.axis_position_error);
        std::printf("  state %.3g %s", p.state_error, p.truth_type == kRevolute ? "deg" : "units");
      }
    }
    std::printf("\n");
  }
}

// Perception only: the clouds of a folder in order, no actions.
EpisodeResult perceive_recorded(const InferJob& job, const InferenceNets& nets) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<std::filesystem::path> files = list_recorded_clouds(job.observations_dir);
  Pipeline pipe(nets, job.episode.pipeline, job.episode.seed);
  EpisodeResult res;
  res.object_id = job.observations_dir.filename().string();
  if (res.object_id.empty()) res.object_id = job.observations_dir.parent_path().filename().string();
  res.policy = "recorded";
  res.seed = job.episode.seed;
  res.resolution = static_cast<int>(nets.grid().resolution);
  for (size_t t = 0; t < files.size(); ++t) {
    const RecordedCloud cloud = read_recorded_cloud(files[t]);
    const auto ts = std::chrono::steady_clock::now();
    const PerceptionStep ps = pipe.observe_cloud(cloud, files[t].string().c_str());
    res.step_points.push_back(pipe.frame().points.to_vector<float>());
    res.step_predicted_labels.push_back(pipe.history_labels());
    if (t == 0) continue;
    StepRecord rec;
    rec.t = static_cast<int>(t);
    rec.perceived_motion = ps.moved;
    rec.part_label = ps.has_joint ? ps.part_label : -1;
    if (ps.has_joint) {
      rec.joint_type = ps.joint.type;
      rec.joint_axis = ps.joint.axis;
      rec.joint_pivot = ps.joint.pivot;
      rec.joint_amount = ps.joint.amount;
    }
    rec.seconds_perception = std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
    if (!job.quiet)
      std::fprintf(stderr, "  %s: %s\n", files[t].filename().string().c_str(),
                   rec.part_label >= 2 ? ("part " + std::to_string(rec.part_label) + " " + type_name(rec.joint_type)).c_str()
                                       : (ps.moved ? "motion seen, no tracked part" : "no motion"));
    res.steps.push_back(rec);
  }
  res.model = pipe.model(res.object_id);
  res.predicted_labels = pipe.history_labels();
  res.seconds_total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace

InferOutcome run_infer_job(const InferJob& job) {
  const int sources = !job.object_dir.empty() + !job.procedural_category.empty() + !job.observations_dir.empty();
  if (sources != 1)
    throw std::invalid_argument("give exactly one of --object DIR, --procedural CATEGORY, --observations DIR");
  const InferenceNets nets = load_inference_nets(job.weights_dir);
  InferJob j = job;
  apply_datagen_config(job.datagen_config.empty() ? default_datagen_config() : datagen::load_datagen_config(job.datagen_config),
                       j.episode);
  j.episode.quiet = job.quiet;
  std::filesystem::create_directories(job.out_dir);

  InferOutcome out;
  if (!job.observations_dir.empty()) {
    out.result = perceive_recorded(j, nets);
  } else {
    datagen::ArticulatedObject obj;
    if (!job.procedural_category.empty()) {
      const std::filesystem::path dir =
          datagen::procedural::generate_object(job.procedural_category, job.object_seed, job.out_dir / "object", true);
      obj = datagen::load_object(dir);
    } else {
      obj = datagen::load_object(job.object_dir);
    }
    if (!job.quiet)
      std::fprintf(stderr, "sfa infer: %s (%s), %zu movable joints, %d steps, policy %s\n", obj.id.c_str(),
                   obj.category.c_str(), obj.movable_joints().size(), j.episode.steps, policy_name(j.episode.policy));
    out.result = run_episode(obj, nets, j.episode);
    out.has_truth = true;
  }
  write_urdf(out.result.model, job.out_dir);
  core::write_text_atomic(job.out_dir / "steps.json", steps_json(out.result));
  write_result_png(job.out_dir / "result.png", result_panels(out.result, nets.grid()), out.result.model);
  if (!job.quiet) {
    print_model(out.result.model);
    if (out.has_truth) print_score(out.result);
  }
  return out;
}

}  // namespace sfa::infer
