// Bullet simulation on the door and drawer fixtures (tests/data/objects/*_fixture, geometry in their URDF
// comments; normalisation is the identity up to 1e-6): joint state round trip, Bullet's link geometry agrees
// with the object's forward kinematics, and the physical actions of SPEC §3.
#include <gtest/gtest.h>

#include "datagen/objects/kinematics.h"
#include "datagen/objects/load_object.h"
#include "datagen/sim/simulation.h"

namespace sfa::datagen {
namespace {

const std::filesystem::path kObjects = std::filesystem::path(SFA_TEST_DATA) / "objects";

ArticulatedObject door() { return load_object(kObjects / "door_fixture"); }
ArticulatedObject drawer() { return load_object(kObjects / "drawer_fixture"); }

// Door: the panel's back face is y = -0.05; a point near its free edge (x = 1) and the push that opens it (+y
// gives +z torque about the hinge line x = -0.9, i.e. toward the upper limit).
const Eigen::Vector3d kDoorFreeEdge(0.9, -0.05, 0.0);
const Eigen::Vector3d kOpenDoor(0, 1, 0);

TEST(Simulation, JointStateRoundTripAndPoses) {
  Simulation sim(door());
  ASSERT_EQ(sim.object().joints.size(), 1u);
  EXPECT_EQ(sim.joint_positions(), (std::vector<double>{0.0}));
  sim.set_joint_positions({0.7});
  EXPECT_NEAR(sim.joint_positions()[0], 0.7, 1e-6);
  EXPECT_EQ(sim.joint_velocities(), (std::vector<double>{0.0}));
  const auto poses = sim.link_poses();
  const auto fk = link_poses(sim.object(), sim.joint_positions());
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_TRUE(poses[1].isApprox(fk[1], 1e-12));
  EXPECT_THROW(sim.set_joint_positions({0.1, 0.2}), std::invalid_argument);
}

// Bullet's own link geometry (convex hulls, probed by rays) follows the object's FK: the door turned by +pi/2
// about +z lies along +y (x in [-0.95, -0.85]), the drawer slid by 0.5 sticks out to x = 1.5.
TEST(Simulation, BulletGeometryFollowsForwardKinematics) {
  Simulation d(door());
  EXPECT_FALSE(d.ray_test({0, 1.5, 0}, {-2, 1.5, 0}).has_value());  // closed: nothing at y = 1.5
  d.set_joint_positions({M_PI / 2});
  auto hit = d.ray_test({0, 1.5, 0}, {-2, 1.5, 0});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->link, 1);
  EXPECT_NEAR(hit->point.x(), -0.85, 0.01);  // hull margin is 0.002
  EXPECT_NEAR(hit->normal.x(), 1.0, 1e-3);

  Simulation s(drawer());
  EXPECT_FALSE(s.ray_test({1.4, 0, 2}, {1.4, 0, -2}).has_value());
  s.set_joint_positions({0.5});
  hit = s.ray_test({1.4, 0, 2}, {1.4, 0, -2});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->link, 1);
  EXPECT_NEAR(hit->point.z(), 0.5, 0.01);
  // The carcass is hit where the drawer is not: its top panel at z = 1.
  hit = s.ray_test({0, 0.975, 2}, {0, 0.975, -2});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->link, 0);
  EXPECT_NEAR(hit->point.z(), 1.0, 0.01);
}

TEST(Simulation, NearestSurfaceFindsTheLinkUnderAPoint) {
  Simulation sim(door());
  SurfacePoint s = sim.nearest_surface({0.5, -0.08, 0.2});
  EXPECT_EQ(s.link, 1);
  EXPECT_NEAR(s.distance, 0.03, 1e-5);
  EXPECT_LT((s.point - Eigen::Vector3d(0.5, -0.05, 0.2)).norm(), 1e-5);
  EXPECT_EQ(sim.nearest_surface({-0.98, 0.0, 0.3}).link, 0);  // inside the post: its side faces are closest
  EXPECT_THROW(sim.hold({0.5, -0.5, 0.0}), std::invalid_argument);  // 0.45 from any surface
}

TEST(Simulation, PushNearFreeEdgeOpensTheDoor) {
  Simulation sim(door());
  const PushResult r = sim.push(kDoorFreeEdge, kOpenDoor);
  EXPECT_EQ(r.link, 1);
  ASSERT_EQ(r.dq.size(), 1u);
  EXPECT_GT(r.dq[0], sim.config().moved_revolute);
  EXPECT_LE(sim.joint_positions()[0], M_PI / 2 + 0.01);
  EXPECT_EQ(r.moved_joints, (std::vector<int>{0}));
  EXPECT_EQ(r.moved_links, (std::vector<int>{1}));
  EXPECT_TRUE(r.any_moved());
  // Settled: velocities are zeroed and a further step without force keeps it still.
  EXPECT_EQ(sim.joint_velocities()[0], 0.0);
  const double q = sim.joint_positions()[0];
  sim.step(60);
  EXPECT_NEAR(sim.joint_positions()[0], q, 1e-6);
}

TEST(Simulation, PushTowardTheLimitOrAlongTheDoorDoesNotMoveIt) {
  Simulation sim(door());
  // Closing further: the lower limit (0) stops it.
  PushResult r = sim.push(kDoorFreeEdge + Eigen::Vector3d(0, 0.1, 0), -kOpenDoor);
  EXPECT_LT(std::abs(r.dq[0]), sim.config().moved_revolute);
  EXPECT_GT(sim.joint_positions()[0], -0.02);
  // Along the panel toward the hinge: no torque about the hinge.
  r = sim.push(kDoorFreeEdge, Eigen::Vector3d(-1, 0, 0));
  EXPECT_LT(std::abs(r.dq[0]), 1e-3);
  EXPECT_FALSE(r.any_moved());
  // Pushing the fixed post moves nothing.
  r = sim.push({-0.95, -0.05, 0.5}, kOpenDoor);
  EXPECT_EQ(r.link, 0);
  EXPECT_EQ(r.dq[0], 0.0);
}

TEST(Simulation, HoldingTheDoorStopsThePush) {
  Simulation sim(door());
  EXPECT_EQ(sim.hold({0.4, -0.05, 0.5}), 1);
  EXPECT_EQ(sim.num_holds(), 1);
  const PushResult r = sim.push(kDoorFreeEdge, kOpenDoor);
  EXPECT_LT(std::abs(r.dq[0]), 0.01);
  EXPECT_FALSE(r.any_moved());
  // Released, the same push opens it.
  sim.release_holds();
  EXPECT_EQ(sim.num_holds(), 0);
  EXPECT_GT(sim.push(kDoorFreeEdge, kOpenDoor).dq[0], sim.config().moved_revolute);
  // A point constraint on the hinge line itself cannot stop the rotation.
  Simulation on_axis(door());
  on_axis.hold(1, {-0.9, 0.0, 0.5});
  EXPECT_GT(on_axis.push(kDoorFreeEdge, kOpenDoor).dq[0], on_axis.config().moved_revolute);
  // Holding the base (the post) changes nothing: the door still opens further.
  Simulation other(door());
  EXPECT_EQ(other.hold({-0.95, -0.05, 0.0}), 0);
  EXPECT_EQ(other.num_holds(), 0);
  EXPECT_GT(other.push(kDoorFreeEdge, kOpenDoor).dq[0], other.config().moved_revolute);
}

TEST(Simulation, DrawerSlidesAlongItsAxisNotSideways) {
  Simulation sim(drawer());
  const Eigen::Vector3d front(1.0, 0.2, 0.1);
  PushResult r = sim.push(front, {1, 0, 0});
  EXPECT_EQ(r.link, 1);
  EXPECT_GT(r.dq[0], sim.config().moved_prismatic);
  EXPECT_LE(sim.joint_positions()[0], 1.0 + 0.01);
  EXPECT_EQ(r.moved_links, (std::vector<int>{1}));

  Simulation side(drawer());
  r = side.push(front, {0, 1, 0});
  EXPECT_LT(std::abs(r.dq[0]), 1e-4);
  EXPECT_FALSE(r.any_moved());
  r = side.push(front, {0, 0, -1});
  EXPECT_LT(std::abs(r.dq[0]), 1e-4);
  // Into the carcass: the lower limit stops it.
  r = side.push(front, {-1, 0, 0});
  EXPECT_LT(std::abs(r.dq[0]), side.config().moved_prismatic);
}

TEST(Simulation, PushIsDeterministic) {
  Simulation a(drawer()), b(drawer());
  const PushResult ra = a.push({1.0, 0.3, -0.2}, {1, 0.2, 0.1});
  const PushResult rb = b.push({1.0, 0.3, -0.2}, {1, 0.2, 0.1});
  EXPECT_EQ(ra.dq, rb.dq);  // bit-identical
  EXPECT_EQ(a.joint_positions(), b.joint_positions());
}

TEST(Simulation, LargerForceMovesFurther) {
  SimConfig strong;
  strong.push_force = 2.0 * strong.push_force;
  Simulation weak_sim(door()), strong_sim(door(), strong);
  const double weak_dq = weak_sim.push(kDoorFreeEdge, kOpenDoor).dq[0];
  const double strong_dq = strong_sim.push(kDoorFreeEdge, kOpenDoor).dq[0];
  EXPECT_GT(strong_dq, weak_dq * 1.3);
}

// An axis-aligned box mesh [lo, hi] (12 triangles, one colour).
Mesh box_mesh(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  Mesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) {
    m.faces.emplace_back(t[0], t[1], t[2]);
    m.face_colors.emplace_back(0.5f, 0.5f, 0.5f);
  }
  return m;
}

// A base plate with a small (0.1-sized, mass 1e-3) part on a prismatic joint along x and another on a revolute
// joint about z, built in code. Such light parts are where explicit damping would go unstable (the armature).
ArticulatedObject light_parts() {
  ArticulatedObject obj;
  obj.id = "light_parts";
  obj.links.resize(3);
  obj.links[0].visual = box_mesh({-1, -1, -1}, {1, 1, -0.9});
  obj.links[1].visual = box_mesh({0, 0, 0}, {0.1, 0.1, 0.1});
  obj.links[2].visual = box_mesh({0, -0.05, 0}, {0.1, 0.05, 0.1});
  for (auto& l : obj.links) l.collision = {l.visual};
  Joint slide{"slide", JointType::Prismatic, false, 0, 1, Eigen::Isometry3d::Identity(), Eigen::Vector3d::UnitX(),
              -1.0, 1.0};
  Joint hinge{"hinge", JointType::Revolute, false, 0, 2, Eigen::Isometry3d::Identity(), Eigen::Vector3d::UnitZ(),
              -1.5, 1.5};
  slide.origin.translation() = Eigen::Vector3d(-0.5, 0, 0);
  hinge.origin.translation() = Eigen::Vector3d(0.5, 0, 0);
  obj.joints = {slide, hinge};
  obj.links[1].parent_joint = 0;
  obj.links[2].parent_joint = 1;
  return obj;
}

// A first-order (damping-dominated) joint driven by generalised force Q for time T moves Q*T/c in total once it
// has settled; Coulomb friction f takes off about f*T/c. Light parts must follow that, not blow up.
TEST(Simulation, LightPartsMoveQuasiStatically) {
  Simulation sim(light_parts());
  const SimConfig& c = sim.config();
  const double T = c.push_steps * c.time_step;
  const double expected = (c.push_force - c.joint_friction) * T / c.joint_damping;  // 0.4988
  PushResult r = sim.push(1, {-0.4, 0.05, 0.05}, {1, 0, 0});
  EXPECT_NEAR(r.dq[0], expected, 0.02 * expected);
  EXPECT_EQ(r.dq[1], 0.0);
  // The hinged part, pushed at lever 0.1 along +y: torque +z, so q grows (the sign a too-light part once flipped);
  // the lever shrinks as it turns, so a bit less than Q*T/c.
  r = sim.push(2, {0.6, -0.05, 0.05}, {0, 1, 0});
  EXPECT_GT(r.dq[1], 0.0);
  const double lever_bound = c.push_force * 0.1 * T / c.joint_damping;  // Q*T/c with Q = F * 0.1
  EXPECT_LT(r.dq[1], lever_bound * 1.02);
  EXPECT_GT(r.dq[1], lever_bound * 0.8);
}

TEST(Simulation, BadArguments) {
  Simulation sim(door());
  EXPECT_THROW(sim.push(kDoorFreeEdge, Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(sim.push(7, kDoorFreeEdge, kOpenDoor), std::invalid_argument);
  EXPECT_THROW(sim.hold(-1, kDoorFreeEdge), std::invalid_argument);
  ArticulatedObject broken = door();
  broken.joints[0].parent_link = 1;  // a loop: door hangs from itself
  EXPECT_THROW(Simulation{broken}, std::invalid_argument);
}

}  // namespace
}  // namespace sfa::datagen
