// The ICP baseline (infer/heuristic_perception.h) on synthetic rigid motions of a box.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <optional>
#include <random>

#include "infer/articulated_model.h"
#include "infer/heuristic_perception.h"
#include "infer/joint_consensus.h"
#include "infer/joint_fit.h"
#include "infer/joint_fusion.h"
#include "infer/metrics.h"
#include "infer/pipeline.h"
#include "models/voxel_volume.h"

using namespace sfa;
using namespace sfa::infer;
using Eigen::Vector3d;
using Eigen::Vector3f;

namespace {

// `n` random points on the surface of the box [lo, hi] (area-weighted faces) with their outward normals.
std::vector<OrientedPoint> box_surface(const Vector3f& lo, const Vector3f& hi, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0, 1);
  const Vector3f e = hi - lo;
  const float areas[3] = {e.y() * e.z(), e.x() * e.z(), e.x() * e.y()};  // faces normal to x, y, z
  const float total = areas[0] + areas[1] + areas[2];
  std::vector<OrientedPoint> out;
  for (int i = 0; i < n; ++i) {
    const float pick = u(rng) * total;
    const int axis = pick < areas[0] ? 0 : pick < areas[0] + areas[1] ? 1 : 2;
    OrientedPoint q;
    q.position = Vector3f(lo.x() + u(rng) * e.x(), lo.y() + u(rng) * e.y(), lo.z() + u(rng) * e.z());
    const bool high = u(rng) < 0.5f;
    q.position[axis] = high ? hi[axis] : lo[axis];
    q.normal[axis] = high ? 1.0f : -1.0f;
    out.push_back(q);
  }
  return out;
}

// `n` random points on a closed disc of radius r and thickness h lying at height z over (cx, cy) (area-weighted:
// top, bottom, rim) with their outward normals.
std::vector<OrientedPoint> disc_surface(float cx, float cy, float z, float r, float h, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0, 1);
  const float cap = static_cast<float>(M_PI) * r * r, rim = 2.0f * static_cast<float>(M_PI) * r * h;
  std::vector<OrientedPoint> out;
  for (int i = 0; i < n; ++i) {
    const float pick = u(rng) * (2 * cap + rim), a = 2.0f * static_cast<float>(M_PI) * u(rng);
    OrientedPoint q;
    if (pick < 2 * cap) {
      const float rho = r * std::sqrt(u(rng));
      const bool top = pick < cap;
      q.position = Vector3f(cx + rho * std::cos(a), cy + rho * std::sin(a), top ? z + h : z);
      q.normal = Vector3f(0, 0, top ? 1.0f : -1.0f);
    } else {
      q.position = Vector3f(cx + r * std::cos(a), cy + r * std::sin(a), z + h * u(rng));
      q.normal = Vector3f(std::cos(a), std::sin(a), 0);
    }
    out.push_back(q);
  }
  return out;
}

std::vector<OrientedPoint> moved(const std::vector<OrientedPoint>& pts, const Eigen::Isometry3d& m) {
  std::vector<OrientedPoint> out;
  for (const auto& p : pts) {
    OrientedPoint q;
    q.position = (m * p.position.cast<double>()).cast<float>();
    q.normal = (m.linear() * p.normal.cast<double>()).cast<float>();
    out.push_back(q);
  }
  return out;
}

// P_t = `sparse` (as FPS leaves it: xyz, normal, rgb 0); V_t = occupancy of the `dense` cloud (as datagen
// voxelises the fused cloud before sampling).
Frame frame_of(const std::vector<OrientedPoint>& sparse, const std::vector<OrientedPoint>& dense,
               const models::VoxelGrid& grid) {
  const int64_t v = grid.resolution;
  Frame f;
  f.points = Tensor::zeros({static_cast<int64_t>(sparse.size()), 9});
  f.voxels = Tensor::zeros({7, v, v, v});
  float* p = f.points.data<float>();
  float* occ = f.voxels.data<float>();
  for (size_t i = 0; i < sparse.size(); ++i)
    for (int a = 0; a < 3; ++a) p[i * 9 + a] = sparse[i].position[a], p[i * 9 + 3 + a] = sparse[i].normal[a];
  for (const auto& q : dense) {
    int64_t idx[3];
    for (int a = 0; a < 3; ++a)
      idx[a] = static_cast<int64_t>(std::floor((q.position[a] - grid.min[a]) / grid.voxel_size()));
    occ[(idx[0] * v + idx[1]) * v + idx[2]] = 1.0f;
  }
  return f;
}

// Sparse points and dense voxels of the boxes, box b moved by motions[b], sampled independently per `seed` (as
// two renders would).
Frame observe(const std::vector<std::pair<Vector3f, Vector3f>>& boxes, const std::vector<Eigen::Isometry3d>& motions,
              unsigned seed, const models::VoxelGrid& grid) {
  std::vector<OrientedPoint> sparse, dense;
  for (size_t b = 0; b < boxes.size(); ++b) {
    const auto s = moved(box_surface(boxes[b].first, boxes[b].second, 1000, seed * 10 + b), motions[b]);
    const auto d = moved(box_surface(boxes[b].first, boxes[b].second, 40000, seed * 10 + b + 5), motions[b]);
    sparse.insert(sparse.end(), s.begin(), s.end());
    dense.insert(dense.end(), d.begin(), d.end());
  }
  return frame_of(sparse, dense, grid);
}

// A door-like slab hinged at (-0.3, -0.4) about an axis tilted off the grid axes, beside a fixed base block.
struct Scene {
  models::VoxelGrid grid;
  Vector3d axis = Vector3d(0.1, 0.2, 1.0).normalized();
  Vector3d pivot = Vector3d(-0.3, -0.4, 0.0);
  Frame before, after;
};

const std::pair<Vector3f, Vector3f> kBase{{-0.5f, 0.0f, -0.5f}, {0.5f, 0.6f, 0.5f}};

Scene rotated_door(double degrees) {
  Scene s;
  s.grid.resolution = 48;
  const std::pair<Vector3f, Vector3f> door{{-0.3f, -0.45f, -0.4f}, {0.4f, -0.35f, 0.4f}};
  const Eigen::Isometry3d open =
      Eigen::Translation3d(s.pivot) * Eigen::AngleAxisd(degrees * M_PI / 180, s.axis) * Eigen::Translation3d(-s.pivot);
  const Eigen::Isometry3d still = Eigen::Isometry3d::Identity();
  s.before = observe({kBase, door}, {still, still}, 1, s.grid);
  s.after = observe({kBase, door}, {still, open}, 2, s.grid);
  return s;
}

// The true step joint of rotated_door(degrees).
StepJoint door_turn(const Scene& s, double degrees) {
  StepJoint j;
  j.type = kRevolute;
  j.axis = s.axis;
  j.pivot = s.pivot;
  j.amount = degrees * M_PI / 180;
  return j;
}

// A drawer box beside the base block, pulled out by `pull_by`.
Scene pulled_drawer(const Vector3d& pull_by) {
  Scene s;
  s.grid.resolution = 48;
  const std::pair<Vector3f, Vector3f> drawer{{0.1f, 0.1f, -0.3f}, {0.5f, 0.5f, -0.1f}};
  const Eigen::Isometry3d still = Eigen::Isometry3d::Identity();
  s.before = observe({kBase, drawer}, {still, still}, 5, s.grid);
  s.after = observe({kBase, drawer}, {still, Eigen::Isometry3d(Eigen::Translation3d(pull_by))}, 6, s.grid);
  return s;
}

}  // namespace

TEST(HeuristicJoint, ScrewAxisOfAKnownRotation) {
  // 30° about the axis (0, 0, 1) through (0.5, -0.2, 0): exactly revolute, pivot on that line.
  const Vector3d axis(0, 0, 1), pivot(0.5, -0.2, 0);
  const Eigen::Isometry3d m =
      Eigen::Translation3d(pivot) * Eigen::AngleAxisd(M_PI / 6, axis) * Eigen::Translation3d(-pivot);
  RigidMotion r;
  r.rotation = m.linear();
  r.translation = m.translation();
  const StepJoint j = joint_from_rigid_motion(r, {0.9, 0, 0.3}, 5.0);
  EXPECT_EQ(j.type, kRevolute);
  EXPECT_NEAR(axis_angle_error_deg(j.axis, axis), 0.0, 1e-9);
  EXPECT_NEAR(axis_position_error(j.pivot, j.axis, pivot, axis), 0.0, 1e-9);
  EXPECT_NEAR(j.pivot.z(), 0.3, 1e-9);  // the axis point nearest the given centre
  EXPECT_NEAR(j.amount * j.axis.dot(axis), M_PI / 6, 1e-9);
  // A pure translation is prismatic along it.
  RigidMotion t;
  t.translation = {0, 0.3, 0.4};
  const StepJoint p = joint_from_rigid_motion(t, {1, 2, 3}, 5.0);
  EXPECT_EQ(p.type, kPrismatic);
  EXPECT_NEAR(axis_angle_error_deg(p.axis, {0, 0.6, 0.8}), 0.0, 1e-9);
  EXPECT_NEAR(p.amount, 0.5, 1e-12);
}

TEST(HeuristicPerception, RotatedDoorGivesItsAxisAndPivot) {
  const Scene s = rotated_door(-30);  // opens away from the base block
  HeuristicPerception heuristic(s.grid);
  const PerceptionStep step = heuristic.update(models::initial_history(s.before.voxels), s.before, s.after);
  ASSERT_TRUE(step.moved);
  ASSERT_TRUE(step.has_joint);
  EXPECT_EQ(step.part_label, 2);
  EXPECT_EQ(step.joint.type, kRevolute);
  RecordProperty("axis_error_deg", std::to_string(axis_angle_error_deg(step.joint.axis, s.axis)));
  RecordProperty("pivot_error", std::to_string(axis_position_error(step.joint.pivot, step.joint.axis, s.pivot, s.axis)));
  RecordProperty("angle_deg", std::to_string(std::abs(step.joint.amount) * 180 / M_PI));
  EXPECT_LT(axis_angle_error_deg(step.joint.axis, s.axis), 1.0);
  EXPECT_LT(axis_position_error(step.joint.pivot, step.joint.axis, s.pivot, s.axis), 0.02);
  EXPECT_NEAR(std::abs(step.joint.amount) * 180 / M_PI, 30.0, 1.5);
  // The history is one-hot; label 2 sits on the door's new pose (centre pivot + R(-30°)·(0.35, 0, 0) ≈
  // (0.003, -0.575, 0)), never on the base block (y >= 0).
  const Tensor& h = step.history;
  ASSERT_EQ(h.shape(), (Shape{7, 48, 48, 48}));
  const std::vector<float> hv = h.to_vector<float>();
  const int64_t n = 48 * 48 * 48;
  Vector3d centre = Vector3d::Zero();
  int count = 0, on_base = 0;
  for (int64_t i = 0; i < n; ++i) {
    float sum = 0;
    for (int c = 0; c < 7; ++c) sum += hv[c * n + i];
    ASSERT_EQ(sum, 1.0f);
    if (hv[2 * n + i] != 1.0f) continue;
    const Vector3d c = Vector3d(-1.5, -1.5, -1.5) +
                       (Vector3d(i / (48 * 48), (i / 48) % 48, i % 48) + Vector3d::Constant(0.5)) * 0.0625;
    centre += c, ++count, on_base += c.y() > 0.05;
  }
  ASSERT_GT(count, 50);
  EXPECT_EQ(on_base, 0);
  EXPECT_LT((centre / count - Vector3d(0.003, -0.575, 0)).norm(), 0.1) << (centre / count).transpose();
}

// A round lid on a box, hinged at its rim about -y, turned 23° open, as the procedural Kettles' lids: a disc fits
// itself under any spin about its normal, so only the hinge's evidence (the rim and the box's opening) pins the
// axis. (This clean synthetic scene gives the hinge with or without the unrefined coarse rotations; the Kettle of
// the unseen eval run whose refinement spun, object 57, needed them: docs/eval.md.)
TEST(HeuristicPerception, RoundLidKeepsItsHingeAxis) {
  models::VoxelGrid grid;
  grid.resolution = 48;
  const Vector3d axis(0, -1, 0), pivot(-0.45, 0, 0.35);
  const Eigen::Isometry3d open = Eigen::Translation3d(pivot) * Eigen::AngleAxisd(23.0 * M_PI / 180, axis) *
                                 Eigen::Translation3d(-pivot);
  auto frame = [&](const Eigen::Isometry3d& lid_pose, unsigned seed) {
    std::vector<OrientedPoint> sparse = box_surface({-0.5f, -0.5f, -0.6f}, {0.5f, 0.5f, 0.3f}, 1500, seed);
    std::vector<OrientedPoint> dense = box_surface({-0.5f, -0.5f, -0.6f}, {0.5f, 0.5f, 0.3f}, 60000, seed + 1);
    const auto lid_sparse = moved(disc_surface(0, 0, 0.3f, 0.45f, 0.05f, 600, seed + 2), lid_pose);
    const auto lid_dense = moved(disc_surface(0, 0, 0.3f, 0.45f, 0.05f, 30000, seed + 3), lid_pose);
    sparse.insert(sparse.end(), lid_sparse.begin(), lid_sparse.end());
    dense.insert(dense.end(), lid_dense.begin(), lid_dense.end());
    return frame_of(sparse, dense, grid);
  };
  const Frame before = frame(Eigen::Isometry3d::Identity(), 11), after = frame(open, 21);
  HeuristicPerception heuristic(grid);
  const PerceptionStep step = heuristic.update(models::initial_history(before.voxels), before, after);
  ASSERT_TRUE(step.has_joint);
  EXPECT_EQ(step.joint.type, kRevolute);
  RecordProperty("axis_error_deg", std::to_string(axis_angle_error_deg(step.joint.axis, axis)));
  RecordProperty("angle_deg", std::to_string(std::abs(step.joint.amount) * 180 / M_PI));
  EXPECT_LT(axis_angle_error_deg(step.joint.axis, axis), 5.0);
  EXPECT_NEAR(std::abs(step.joint.amount) * 180 / M_PI, 23.0, 3.0);
}

TEST(HeuristicPerception, TranslatedDrawerIsPrismatic) {
  Scene s;
  s.grid.resolution = 48;
  const Vector3d direction = Vector3d(0.2, -1, 0.1).normalized();
  const Eigen::Isometry3d pull(Eigen::Translation3d(0.35 * direction));
  const std::pair<Vector3f, Vector3f> drawer{{-0.3f, -0.5f, -0.2f}, {0.3f, -0.1f, 0.1f}};
  const Eigen::Isometry3d still = Eigen::Isometry3d::Identity();
  s.before = observe({kBase, drawer}, {still, still}, 3, s.grid);
  s.after = observe({kBase, drawer}, {still, pull}, 4, s.grid);
  HeuristicPerception heuristic(s.grid);
  const PerceptionStep step = heuristic.update(models::initial_history(s.before.voxels), s.before, s.after);
  ASSERT_TRUE(step.has_joint);
  EXPECT_EQ(step.joint.type, kPrismatic);
  RecordProperty("axis_error_deg", std::to_string(axis_angle_error_deg(step.joint.axis, direction)));
  RecordProperty("amount", std::to_string(step.joint.amount));
  EXPECT_LT(axis_angle_error_deg(step.joint.axis, direction), 2.0);
  EXPECT_NEAR(step.joint.amount, 0.35, 0.03);
}

TEST(HeuristicPerception, TranslationOfChangeFindsTheDrawersPull) {
  const Vector3d pull_by(0.4, 0.05, 0.0);  // out of the base along +x, as a procedural drawer
  const Scene s = pulled_drawer(pull_by);
  const HeuristicPerception heuristic(s.grid);
  const ChangeRegion change = heuristic.change_region(s.before, s.after);
  const std::optional<Translation> found = heuristic.translation_of_change(change);
  ASSERT_TRUE(found.has_value());
  const Vector3d t = found->translation;
  RecordProperty("translation", std::to_string(t.x()) + " " + std::to_string(t.y()) + " " + std::to_string(t.z()));
  EXPECT_LT(axis_angle_error_deg(t, pull_by), 3.0) << t.transpose();
  EXPECT_NEAR(t.norm(), pull_by.norm(), 0.04);
  // Its score is surface_explained_fraction of that translation: most of the surface that left lands on what
  // arrived, and the true pull explains about as much.
  RigidMotion pull, none;
  pull.translation = pull_by;
  const RigidMotion found_motion{Eigen::Matrix3d::Identity(), t};
  EXPECT_DOUBLE_EQ(found->score, heuristic.surface_explained_fraction(change, found_motion));
  EXPECT_NEAR(heuristic.surface_explained_fraction(change, pull), found->score, 0.1);
  EXPECT_GT(found->score, 0.6);
  EXPECT_EQ(heuristic.surface_explained_fraction(change, none), 0.0);  // the identity displaces nothing
  // The pull the other way round (the drawer pushed back in) is found as the opposite translation.
  const ChangeRegion back = heuristic.change_region(s.after, s.before);
  const std::optional<Translation> pushed = heuristic.translation_of_change(back);
  ASSERT_TRUE(pushed.has_value());
  EXPECT_LT(axis_angle_error_deg(pushed->translation, pull_by), 3.0) << pushed->translation.transpose();
  EXPECT_LT(pushed->translation.dot(pull_by), 0.0);
  EXPECT_NEAR(pushed->translation.norm(), pull_by.norm(), 0.04);
  // Nothing moved: no translation.
  EXPECT_FALSE(heuristic.translation_of_change(heuristic.change_region(s.before, s.before)).has_value());
}

// A drawer pulled out from under a table top vacates little: its sides fill the voxels of its old front (6–13
// vacated points against 78–98 arrived on a procedural Table). One large side is enough for translation_of_change;
// the other needs only 4 points (kMinSmallSidePoints), as the refinement runs on the region around the change.
TEST(HeuristicPerception, TranslationOfChangeWithLittleVacated) {
  const Vector3d pull_by(0.4, 0.05, 0.0);
  const Scene s = pulled_drawer(pull_by);
  const HeuristicPerception heuristic(s.grid);
  ChangeRegion change = heuristic.change_region(s.before, s.after);
  ASSERT_GT(change.vacated.size(), 20u);
  ASSERT_GT(change.arrived.size(), 20u);
  EXPECT_FALSE(heuristic.one_sided(change));  // update() registers this one
  change.vacated.resize(8);
  EXPECT_TRUE(heuristic.one_sided(change));
  const std::optional<Translation> found = heuristic.translation_of_change(change);
  ASSERT_TRUE(found.has_value());
  EXPECT_LT(axis_angle_error_deg(found->translation, pull_by), 5.0) << found->translation.transpose();
  EXPECT_NEAR(found->translation.norm(), pull_by.norm(), 0.05);
  change.vacated.resize(3);  // fewer than kMinSmallSidePoints: nothing to say
  EXPECT_FALSE(heuristic.translation_of_change(change).has_value());
  change.arrived.resize(10);  // both sides small: too little change to be one-sided
  EXPECT_FALSE(heuristic.one_sided(change));
}

// surface_explained_fraction on hand-made points (48^3 grid: a voxel is 0.0625, the points 0.1 apart): the
// larger of the vacated share a motion puts onto the region at t and the arrived share its inverse puts back.
TEST(HeuristicPerception, SurfaceExplainedFractionCountsTheChangedSurface) {
  models::VoxelGrid grid;
  grid.resolution = 48;
  const HeuristicPerception heuristic(grid);
  auto row = [](float x, float z) {
    std::vector<OrientedPoint> out(10);
    for (int i = 0; i < 10; ++i) out[i].position = Vector3f(x, 0.1f * i, z);
    return out;
  };
  auto join = [](std::vector<OrientedPoint> a, const std::vector<OrientedPoint>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  ChangeRegion c;
  c.vacated = join(row(0, 0), row(0, 0.5f));  // 20 points left; half of them go out of sight
  c.arrived = row(0.5f, 0);                   // 10 arrived: the first row moved by +0.5 in x
  c.region_prev = join(c.vacated, row(-0.8f, 0));  // static points around the change count for neither side
  c.region_cur = join(c.arrived, row(-0.8f, 0));
  RigidMotion slide, short_slide, none;
  slide.translation = Vector3d(0.5, 0, 0);
  short_slide.translation = Vector3d(0.25, 0, 0);
  // Forward: 10 of the 20 vacated points land on the arrived row (0.5); back: all 10 arrived ones (1.0).
  EXPECT_DOUBLE_EQ(heuristic.surface_explained_fraction(c, slide), 1.0);
  EXPECT_DOUBLE_EQ(heuristic.surface_explained_fraction(c, short_slide), 0.0);
  EXPECT_DOUBLE_EQ(heuristic.surface_explained_fraction(c, none), 0.0);
  c.arrived = join(c.arrived, row(0.5f, 0.9f));  // 10 more arrived that no motion of these brings: back 0.5
  c.region_cur = join(c.arrived, row(-0.8f, 0));
  EXPECT_DOUBLE_EQ(heuristic.surface_explained_fraction(c, slide), 0.5);
  EXPECT_DOUBLE_EQ(heuristic.surface_explained_fraction(ChangeRegion{}, slide), 0.0);  // nothing changed
}

TEST(HeuristicPerception, NothingMovedKeepsTheHistory) {
  const Scene s = rotated_door(0);
  HeuristicPerception heuristic(s.grid);
  const Tensor h0 = models::initial_history(s.before.voxels);
  const PerceptionStep step = heuristic.update(h0, s.before, s.before);
  EXPECT_FALSE(step.moved);
  EXPECT_FALSE(step.has_joint);
  EXPECT_EQ(step.part_label, -1);
  EXPECT_EQ(step.history.to_vector<float>(), h0.to_vector<float>());
}

// infer/joint_fit.h: a step joint's rigid motion, and the choice among readings of one step by how much of the
// changed surface each explains.
TEST(JointFit, MotionOfAStepJoint) {
  StepJoint hinge;  // a quarter turn about +z through (1, 0, 0)
  hinge.type = kRevolute;
  hinge.axis = Vector3d(0, 0, 2);  // not unit: normalised
  hinge.pivot = Vector3d(1, 0, 5);
  hinge.amount = M_PI / 2;
  const RigidMotion r = motion_of_step_joint(hinge);
  EXPECT_LT((r.rotation * Vector3d(2, 0, 0) + r.translation - Vector3d(1, 1, 0)).norm(), 1e-12);
  EXPECT_LT((r.rotation * Vector3d(1, 0, -3) + r.translation - Vector3d(1, 0, -3)).norm(), 1e-12);  // on the axis
  StepJoint slide;
  slide.type = kPrismatic;
  slide.axis = Vector3d(0, 3, 4);
  slide.amount = -0.5;
  const RigidMotion t = motion_of_step_joint(slide);
  EXPECT_LT((t.rotation - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_LT((t.translation - Vector3d(0, -0.3, -0.4)).norm(), 1e-12);
}

TEST(JointFit, TheReadingThatExplainsTheChangeIsKept) {
  const Scene s = rotated_door(-30);
  const HeuristicPerception heuristic(s.grid);
  const ChangeRegion change = heuristic.change_region(s.before, s.after);
  const StepJoint right = door_turn(s, -30);
  StepJoint tilted = right;  // the hinge turned 40° about x: a registration that settled on a wrong screw
  tilted.axis = Eigen::AngleAxisd(40 * M_PI / 180, Vector3d::UnitX()) * s.axis;
  StepJoint slide;  // a drawer's reading of the same change
  slide.type = kPrismatic;
  slide.axis = Vector3d(0, -1, 0);
  slide.amount = 0.2;
  const JointFit fit = best_fitting_joint(heuristic, change, {tilted, right, slide});
  ASSERT_EQ(fit.fractions.size(), 3u);
  RecordProperty("fractions", std::to_string(fit.fractions[0]) + " " + std::to_string(fit.fractions[1]) + " " +
                                  std::to_string(fit.fractions[2]));
  EXPECT_EQ(fit.index, 1);
  EXPECT_GT(fit.fractions[1], 0.9);
  EXPECT_LT(fit.fractions[0], fit.fractions[1] - 0.1);
  EXPECT_LT(fit.fractions[2], fit.fractions[1] - 0.1);
  // The first reading stays on a tie and where the better one is within the margin.
  EXPECT_EQ(best_fitting_joint(heuristic, change, {right, right}).index, 0);
  EXPECT_EQ(best_fitting_joint(heuristic, change, {tilted, right}, fit.fractions[1] - fit.fractions[0]).index, 0);
  EXPECT_EQ(best_fitting_joint(heuristic, change, {right, tilted}).index, 0);
  EXPECT_THROW(best_fitting_joint(heuristic, change, {}), std::invalid_argument);
}

// slide_instead_of_turn: a drawer pulled out along +x is explained as well by a half-turn about the vertical
// midway between its old and new places (a box maps onto itself under a half-turn about its own vertical axis),
// the registration's "flip"; the slide wins. A door's true 45° turn stays a turn, and so do a turn that
// explains too little of the change and a small turn.
TEST(JointFit, ALargeTurnThatATranslationExplainsAsWellIsASlide) {
  const Vector3d pull_by(0.4, 0.0, 0.0);
  const Scene s = pulled_drawer(pull_by);
  const HeuristicPerception heuristic(s.grid);
  const ChangeRegion change = heuristic.change_region(s.before, s.after);
  StepJoint flip;
  flip.type = kRevolute;
  flip.axis = Vector3d::UnitZ();
  flip.pivot = Vector3d(0.5, 0.3, 0.0);  // midway between the box's centres (0.3, 0.3) and (0.7, 0.3)
  flip.amount = M_PI;
  const double flip_explains = heuristic.surface_explained_fraction(change, motion_of_step_joint(flip));
  RecordProperty("flip_explains", std::to_string(flip_explains));
  ASSERT_GE(flip_explains, kSlideMinExplained);
  const std::optional<Vector3d> slide = slide_instead_of_turn(heuristic, change, flip, kTranslationScoreShare);
  ASSERT_TRUE(slide.has_value());
  EXPECT_LT(axis_angle_error_deg(*slide, pull_by), 3.0) << slide->transpose();
  EXPECT_NEAR(slide->norm(), 0.4, 0.04);
  // A turn of at most kSlideMinTurnRad stays a turn.
  StepJoint small = flip;
  small.amount = kSlideMinTurnRad;
  EXPECT_FALSE(slide_instead_of_turn(heuristic, change, small, kTranslationScoreShare).has_value());
  // A turn that explains little of the change (its pivot far off) says nothing against a hinge.
  StepJoint poor = flip;
  poor.pivot = Vector3d(-0.8, -0.8, 0.0);
  ASSERT_LT(heuristic.surface_explained_fraction(change, motion_of_step_joint(poor)), kSlideMinExplained);
  EXPECT_FALSE(slide_instead_of_turn(heuristic, change, poor, kTranslationScoreShare).has_value());
  StepJoint prismatic = flip;
  prismatic.type = kPrismatic;
  EXPECT_FALSE(slide_instead_of_turn(heuristic, change, prismatic, kTranslationScoreShare).has_value());

  // The door's true 45° turn: no translation explains 80 % as much of it.
  const Scene d = rotated_door(-45);
  const ChangeRegion door_change = heuristic.change_region(d.before, d.after);
  const StepJoint door = door_turn(d, -45);
  const double door_explains = heuristic.surface_explained_fraction(door_change, motion_of_step_joint(door));
  RecordProperty("door_turn_explains", std::to_string(door_explains));
  ASSERT_GE(door_explains, kSlideMinExplained);  // so the translation is what decides
  EXPECT_FALSE(slide_instead_of_turn(heuristic, door_change, door, kTranslationScoreShare).has_value());
}

// infer/joint_consensus.h: a door opened and closed again, the opening's reading 40° off. The median of the two
// readings sits between them; the reading that explains both moves is the hinge.
TEST(JointConsensus, TheReadingThatExplainsEveryMoveWins) {
  const Scene s = rotated_door(-30);
  const HeuristicPerception heuristic(s.grid);
  const std::vector<int32_t> labels(s.grid.num_voxels(), 2);  // only the door's voxels change
  const MoveEvidence opening = move_evidence(heuristic, s.before, s.after, labels, 2, s.grid);
  const MoveEvidence closing = move_evidence(heuristic, s.after, s.before, labels, 2, s.grid);
  ASSERT_GT(opening.moved_points.size(), 50u);
  ASSERT_GT(closing.moved_points.size(), 50u);
  StepJoint closed;
  closed.type = kRevolute;
  closed.axis = s.axis;
  closed.pivot = s.pivot;
  closed.amount = 30 * M_PI / 180;
  StepJoint tilted = closed;
  tilted.axis = Eigen::AngleAxisd(40 * M_PI / 180, Vector3d::UnitX()) * s.axis;
  tilted.amount = -30 * M_PI / 180;
  // The amount about the true hinge, re-fitted on the opening: -30°.
  EXPECT_NEAR(refit_amount(closed, opening, s.grid).amount * 180 / M_PI, -30.0, 2.0);
  const PartJoint median = fuse_step_joints({tilted, closed});
  EXPECT_GT(axis_angle_error_deg(median.axis, s.axis), 10.0);
  const PartJoint fused = consensus_joint(heuristic, {tilted, closed}, {opening, closing}, s.grid);
  RecordProperty("axis_error_deg", std::to_string(axis_angle_error_deg(fused.axis, s.axis)));
  EXPECT_EQ(fused.type, kRevolute);
  EXPECT_EQ(fused.num_estimates, 2);
  EXPECT_LT(axis_angle_error_deg(fused.axis, s.axis), 1.0);
  EXPECT_LT(axis_position_error(fused.pivot, fused.axis, s.pivot, s.axis), 0.02);
  EXPECT_NEAR(fused.motion, 0.0, 3 * M_PI / 180);  // opened and closed again
  EXPECT_NEAR((fused.observed_upper - fused.observed_lower) * 180 / M_PI, 30.0, 3.0);
  // One reading is the reading; mismatched lengths and none are errors.
  EXPECT_LT(axis_angle_error_deg(consensus_joint(heuristic, {closed}, {closing}, s.grid).axis, s.axis), 1e-9);
  EXPECT_THROW(consensus_joint(heuristic, {closed}, {}, s.grid), std::invalid_argument);
  EXPECT_THROW(consensus_joint(heuristic, {}, {}, s.grid), std::invalid_argument);
}

TEST(JointConsensus, FusionNames) {
  EXPECT_TRUE(parse_joint_fusion("consensus"));
  EXPECT_FALSE(parse_joint_fusion("median"));
  EXPECT_STREQ(joint_fusion_name(true), "consensus");
  EXPECT_STREQ(joint_fusion_name(false), "median");
  EXPECT_TRUE(PipelineConfig{}.consensus_joint);  // the default
  EXPECT_THROW(parse_joint_fusion("mean"), std::invalid_argument);
}
