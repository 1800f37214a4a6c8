// The loop's own pieces: joint fusion over steps, the motion-amount search, the oracle bookkeeping of the Pipeline
// (ground truth fed in place of the nets gives the exact model), and the whole loop with tiny nets writing every file.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "datagen/episodes/datagen_config.h"
#include "datagen/episodes/episode.h"
#include "datagen/objects/load_object.h"
#include "datagen/procedural/categories.h"
#include "infer/default_config.h"
#include "infer/frame.h"
#include "infer/infer_job.h"
#include "infer/joint_fusion.h"
#include "infer/metrics.h"
#include "infer/motion_amount.h"
#include "infer/pipeline.h"
#include "models/voxel_volume.h"
#include "tests/infer/tiny_weights.h"
#include "tests/common/helpers.h"

using namespace sfa;
using namespace sfa::infer;
using sfa::infer::testing::write_tiny_weights;

namespace {

StepJoint revolute(Eigen::Vector3d axis, Eigen::Vector3d pivot, double amount) {
  StepJoint s;
  s.type = kRevolute;
  s.axis = axis.normalized();
  s.pivot = pivot;
  s.amount = amount;
  return s;
}

}  // namespace

TEST(JointFusion, MedianWithAFlippedSignAxis) {
  // Three estimates of a hinge along +z through (0.5, 0.2, *); the second has the flipped axis (and so a flipped
  // amount), the third is a little off. The pivots slide along the axis; their foot points agree.
  std::vector<StepJoint> steps = {revolute({0, 0, 1}, {0.5, 0.2, 0.3}, 0.4),
                                  revolute({0, 0, -1}, {0.5, 0.2, -0.7}, -0.3),
                                  revolute({0.1, 0, 1}, {0.52, 0.2, 0.0}, 0.2)};
  const PartJoint j = fuse_step_joints(steps);
  EXPECT_EQ(j.type, kRevolute);
  EXPECT_EQ(j.num_estimates, 3);
  // Median of the aligned components: x = median(0, 0, 0.0995) = 0, y = 0, z = median(1, 1, 0.995) = 1.
  EXPECT_NEAR(std::abs(j.axis.z()), 1.0, 1e-12);
  EXPECT_NEAR(j.axis.x(), 0.0, 1e-12);
  EXPECT_NEAR(j.pivot.x(), 0.5, 1e-12);
  EXPECT_NEAR(j.pivot.y(), 0.2, 1e-12);
  // Aligned with +z the motions are +0.4, +0.3, +0.2 (0.1 off-axis tilt keeps the third's sign): q = 0, .4, .7, .9;
  // relative to the final state: [-0.9, 0].
  const double s = j.axis.z() > 0 ? 1 : -1;
  EXPECT_NEAR(s * j.motion, 0.9, 1e-12);
  EXPECT_NEAR(j.observed_upper - j.observed_lower, 0.9, 1e-12);
}

TEST(JointFusion, TypeByMajority) {
  std::vector<StepJoint> steps(3, revolute({1, 0, 0}, {0, 0, 0}, 0.1));
  steps[0].type = kPrismatic;
  EXPECT_EQ(fuse_step_joints(steps).type, kRevolute);
  steps[1].type = kPrismatic;
  EXPECT_EQ(fuse_step_joints(steps).type, kPrismatic);
  EXPECT_THROW(fuse_step_joints({}), std::invalid_argument);
}

TEST(MotionAmount, RecoversARotationAndATranslation) {
  models::VoxelGrid grid;
  grid.resolution = 48;
  const int64_t v = grid.resolution;
  const double size = grid.voxel_size();
  // A door: a plate of points in the plane y = 0 from x = 0 to 0.8, hinged on the z axis through the origin.
  std::vector<Eigen::Vector3f> before;
  for (double x = 0.05; x < 0.8; x += 0.02)
    for (double z = -0.5; z < 0.5; z += 0.02) before.emplace_back(x, 0.0, z);
  auto occupancy = [&](const std::vector<Eigen::Vector3f>& pts) {
    std::vector<uint8_t> occ(v * v * v, 0);
    for (const auto& p : pts) {
      int64_t i[3];
      for (int a = 0; a < 3; ++a) i[a] = static_cast<int64_t>(std::floor((p[a] - grid.min[a]) / size));
      occ[(i[0] * v + i[1]) * v + i[2]] = 1;
    }
    return occ;
  };
  const std::vector<uint8_t> occ = occupancy(before);
  const double angle = 0.6;
  const Eigen::Matrix3f r = Eigen::AngleAxisf(static_cast<float>(angle), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  std::vector<Eigen::Vector3f> after;
  for (const auto& p : before) after.push_back(r * p);
  const MotionAmount m = estimate_motion_amount(after, occ, grid, kRevolute, {0, 0, 1}, {0, 0, 0});
  // Occupancy knows the plate to a voxel: at the plate's far end (lever 0.8) half a voxel is 0.039 rad.
  const double tolerance = 0.5 * size / 0.8 + 0.005;
  EXPECT_NEAR(m.amount, angle, tolerance);
  EXPECT_GT(m.score, 0.9);
  // The flipped axis gives the flipped angle.
  EXPECT_NEAR(estimate_motion_amount(after, occ, grid, kRevolute, {0, 0, -1}, {0, 0, 0}).amount, -angle, tolerance);

  std::vector<Eigen::Vector3f> slid;
  for (const auto& p : before) slid.push_back(p + Eigen::Vector3f(0, 0.3f, 0));
  const MotionAmount d = estimate_motion_amount(slid, occ, grid, kPrismatic, {0, 1, 0}, {0.4, 0, 0});
  EXPECT_NEAR(d.amount, 0.3, size / 2);
}

namespace {

// Ground truth in place of the nets: H_t = one-hot of H_t^gt, the step's joint = the recorded move's joint.
class TruthPerception : public Perception {
 public:
  explicit TruthPerception(const datagen::dataset::EpisodeRecord& ep, int64_t v) : ep_(ep), v_(v) {}
  const char* name() const override { return "truth"; }
  PerceptionStep update(const Tensor&, const Frame&, const Frame&) override {
    ++t_;
    const auto& h = ep_.steps[t_].history;
    PerceptionStep s;
    s.history = models::one_hot_labels(models::densify_labels_ijk(h.ijk, h.labels, v_));
    const datagen::dataset::MoveRecord& m = ep_.steps[t_ - 1].move;
    s.moved = true;
    if (m.label >= 2) {
      s.part_label = m.label;
      s.has_joint = true;
      s.joint.type = m.joint_type;
      s.joint.axis = Eigen::Vector3d(m.axis[0], m.axis[1], m.axis[2]);
      s.joint.pivot = Eigen::Vector3d(m.pivot[0], m.pivot[1], m.pivot[2]);
      s.joint.amount = m.amount;
    }
    return s;
  }

 private:
  const datagen::dataset::EpisodeRecord& ep_;
  int64_t v_;
  int t_ = 0;
};

}  // namespace

TEST(Loop, GroundTruthInPlaceOfTheNetsGivesTheExactModel) {
  // A procedural two-part object (a box with one lid or door) through a datagen episode: its recorded frames and
  // targets drive the Pipeline, with the truth as perception.
  const std::filesystem::path dir = sfa::testing::fresh_temp_dir("loop", "truth");
  const datagen::ArticulatedObject obj =
      datagen::load_object(datagen::procedural::generate_object("Microwave", 11, dir, true));
  datagen::DatagenConfig config = default_datagen_config();
  const datagen::EpisodePlan plan = datagen::plan_episode(obj, config.episode, 3);
  const datagen::dataset::EpisodeRecord ep = datagen::simulate_episode(obj, plan, config, 3);
  const InferenceNets nets = load_inference_nets(write_tiny_weights(dir / "weights"));
  const int64_t v = nets.grid().resolution;

  PipelineConfig pc;
  pc.observation = config.observation;
  Pipeline pipe(nets, pc, 1, std::make_unique<TruthPerception>(ep, v));
  for (const auto& step : ep.steps) {
    Frame f;
    f.points = Tensor::from_vector(step.points, {static_cast<int64_t>(step.points.size() / 9), 9});
    f.voxels = models::densify_features_ijk(step.voxels.ijk, step.voxels.features, 7, v);
    pipe.observe(f);
  }
  ASSERT_EQ(pipe.steps(), static_cast<int>(plan.moves.size()));
  // Final labels = H_T^gt exactly.
  const auto& last = ep.steps.back().history;
  const std::vector<int64_t> truth = models::densify_labels_ijk(last.ijk, last.labels, v).to_vector<int64_t>();
  const std::vector<int32_t> predicted = pipe.history_labels();
  for (size_t x = 0; x < truth.size(); ++x) ASSERT_EQ(predicted[x], truth[x]) << "voxel " << x;

  const ArticulatedModel m = pipe.model(obj.id);
  const int movable = static_cast<int>(datagen::plannable_joints(obj).size());
  ASSERT_EQ(static_cast<int>(m.parts.size()), 1 + movable);
  for (const ModelPart& part : m.parts) {
    EXPECT_FALSE(part.mesh.empty()) << part.name;
    if (!part.has_joint) continue;
    // The GT joint of this label: every move of it has the same axis (parts hang off the base).
    double total = 0;
    const datagen::dataset::MoveRecord* any = nullptr;
    for (const auto& s : ep.steps)
      if (s.has_move && s.move.label == part.label) {
        total += s.move.amount;
        any = &s.move;
      }
    ASSERT_NE(any, nullptr);
    const Eigen::Vector3d axis(any->axis[0], any->axis[1], any->axis[2]);
    const Eigen::Vector3d pivot(any->pivot[0], any->pivot[1], any->pivot[2]);
    EXPECT_EQ(part.joint.type, any->joint_type);
    EXPECT_NEAR(std::abs(part.joint.axis.dot(axis)), 1.0, 1e-6);
    const double s = part.joint.axis.dot(axis) > 0 ? 1 : -1;
    EXPECT_NEAR(s * part.joint.motion, total, 1e-6);
    if (part.joint.type == kRevolute) {  // the fused pivot lies on the GT axis line
      const Eigen::Vector3d d = part.joint.pivot - pivot;
      EXPECT_NEAR((d - d.dot(axis) * axis).norm(), 0.0, 1e-5);
    }
  }
}

TEST(Loop, TinyNetsRunTheWholeLoopAndWriteEveryFile) {
  const std::filesystem::path dir = sfa::testing::fresh_temp_dir("loop", "tiny");
  InferJob job;
  job.procedural_category = "Microwave";
  job.object_seed = 4;
  job.weights_dir = write_tiny_weights(dir / "weights");
  job.out_dir = dir / "out";
  job.episode.steps = 2;
  job.episode.seed = 9;
  job.quiet = true;
  for (const char* policy : {"learned", "gt", "random"}) {
    job.episode.policy = parse_policy(policy);
    const InferOutcome out = run_infer_job(job);
    EXPECT_EQ(out.result.steps.size(), 2u) << policy;
    for (const char* f : {"model.urdf", "steps.json", "result.png"})
      EXPECT_TRUE(std::filesystem::is_regular_file(job.out_dir / f)) << policy << ": " << f;
    // Random weights give no confident part (no mesh), but the URDF still has every link.
    std::ifstream urdf(job.out_dir / "model.urdf");
    std::stringstream u;
    u << urdf.rdbuf();
    EXPECT_NE(u.str().find("<link name=\"base\""), std::string::npos) << policy;
    std::ifstream in(job.out_dir / "steps.json");
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find("\"policy\": \"" + std::string(policy == std::string("gt") ? "gt" : policy) + "\""),
              std::string::npos);
  }
}

TEST(Loop, TheOraclePolicyMovesAnUndiscoveredPart) {
  const std::filesystem::path dir = sfa::testing::fresh_temp_dir("loop", "oracle");
  const datagen::ArticulatedObject obj =
      datagen::load_object(datagen::procedural::generate_object("StorageFurniture", 2, dir, true));
  EpisodeOptions opt;
  apply_datagen_config(default_datagen_config(), opt);
  opt.policy = ActionPolicy::Oracle;
  opt.steps = 2;
  opt.seed = 1;
  const EpisodeResult r = run_episode(obj, load_inference_nets(write_tiny_weights(dir / "weights")), opt);
  // Each of the first steps moves a joint no earlier step moved.
  ASSERT_EQ(r.steps.size(), 2u);
  EXPECT_TRUE(r.steps[0].optimal);
  ASSERT_FALSE(r.steps[0].moved_joints.empty());
  if (datagen::plannable_joints(obj).size() >= 2) {
    EXPECT_TRUE(r.steps[1].optimal);
  }
  // The action diagnosis: GT-Act holds the base and pushes an undiscovered part along its canonical motion.
  for (const StepRecord& s : r.steps) {
    EXPECT_EQ(s.hold_joint, -1) << "step " << s.t;
    EXPECT_GE(s.push_joint, 0) << "step " << s.t;
    EXPECT_TRUE(s.push_on_target) << "step " << s.t;
    EXPECT_LT(s.push_direction_error_deg, 0.01) << "step " << s.t;
  }
  const EpisodeScore score = score_episode(r, 200);
  EXPECT_DOUBLE_EQ(score.push_on_target_ratio, 1.0);
  EXPECT_DOUBLE_EQ(score.hold_on_base_ratio, 1.0);
  EXPECT_LT(score.push_direction_error_deg, 0.01);
}

TEST(Loop, MissingOrMismatchedWeightsAreOneClearError) {
  const std::filesystem::path dir = sfa::testing::fresh_temp_dir("loop", "weights");
  try {
    load_inference_nets(dir);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("hold.h5: missing"), std::string::npos) << e.what();
  }
  write_tiny_weights(dir);
  std::filesystem::copy_file(dir / "push.h5", dir / "joint.h5", std::filesystem::copy_options::overwrite_existing);
  try {
    load_inference_nets(dir);
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("joint.h5"), std::string::npos) << e.what();
  }
}

TEST(Frame, RecordedCloudsAreValidated) {
  datagen::ObservationConfig oc = default_datagen_config().observation;
  models::VoxelGrid grid;
  RecordedCloud c;
  EXPECT_THROW(frame_from_cloud(c, oc, grid, 0, "c"), std::invalid_argument);  // empty
  for (int i = 0; i < 3000; ++i) {
    const double a = i * 0.01, b = i * 0.37;
    c.xyz.emplace_back(0.5 * std::cos(a) * std::sin(b), 0.5 * std::sin(a) * std::sin(b), 0.5 * std::cos(b));
    c.rgb.emplace_back(0.5f, 0.5f, 0.5f);
  }
  const Frame f = frame_from_cloud(c, oc, grid, 0, "sphere");
  EXPECT_EQ(f.points.size(0), oc.num_points);
  const std::vector<float> vox = f.voxels.to_vector<float>();
  const int64_t vol = vox.size() / 7;
  int64_t occupied = 0;
  for (int64_t x = 0; x < vol; ++x) occupied += vox[x] > 0;
  EXPECT_GT(occupied, 100);  // a sphere of radius 0.5 covers hundreds of 1/16-unit voxels
  const std::vector<float> pts = f.points.to_vector<float>();
  for (int64_t i = 0; i < f.points.size(0); ++i) {
    const Eigen::Vector3f p(pts[9 * i], pts[9 * i + 1], pts[9 * i + 2]), n(pts[9 * i + 3], pts[9 * i + 4], pts[9 * i + 5]);
    ASSERT_NEAR(n.norm(), 1.0f, 1e-4f);
    ASSERT_GT(n.dot(p), 0.0f) << "normals are oriented away from the cloud's centre";
  }
  RecordedCloud bad = c;
  bad.xyz[17].x() = std::nanf("");
  try {
    frame_from_cloud(bad, oc, grid, 0, "scan.ply");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scan.ply: point 17"), std::string::npos) << e.what();
  }
  RecordedCloud far = c;
  for (auto& p : far.xyz) p += Eigen::Vector3f(10, 0, 0);
  EXPECT_THROW(frame_from_cloud(far, oc, grid, 0, "far"), std::invalid_argument);
}
