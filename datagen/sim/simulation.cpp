#include "datagen/sim/simulation.h"

#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <BulletDynamics/Featherstone/btMultiBodyPoint2Point.h>
#include <LinearMath/btConvexHullComputer.h>
#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <stdexcept>

#include "datagen/objects/kinematics.h"

namespace sfa::datagen {

namespace {

// Collision filtering: links are in kObjectGroup and only collide with kQueryGroup (ray tests), never with each
// other (SPEC §9: convex hulls of nested parts overlap).
constexpr int kObjectGroup = 1;
constexpr int kQueryGroup = 2;

btVector3 bt(const Eigen::Vector3d& v) { return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z())); }
Eigen::Vector3d eig(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
btQuaternion bt_rotation(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w()));
}

// Mass properties of one link: a solid box over the link-frame bounding box of its geometry.
struct LinkInertia {
  double mass = 0;
  Eigen::Vector3d diagonal = Eigen::Vector3d::Zero();  // principal moments, axes = link frame axes
  Eigen::Vector3d com = Eigen::Vector3d::Zero();       // in the link frame
};

LinkInertia box_inertia(const Link& link, const SimConfig& cfg) {
  Eigen::AlignedBox3d box;
  for (const auto& piece : link.collision)
    for (const auto& v : piece.vertices) box.extend(v.cast<double>());
  if (box.isEmpty())
    for (const auto& v : link.visual.vertices) box.extend(v.cast<double>());
  LinkInertia out;
  if (box.isEmpty()) {  // geometry-less helper link: a small cube at the link origin
    out.mass = cfg.helper_mass;
    out.diagonal.setConstant(cfg.helper_mass * 2 * cfg.min_box_side * cfg.min_box_side / 12);
    return out;
  }
  const Eigen::Vector3d d = box.sizes().cwiseMax(cfg.min_box_side);
  out.mass = cfg.density * d.prod();
  out.diagonal = out.mass / 12 * Eigen::Vector3d(d.y() * d.y() + d.z() * d.z(), d.x() * d.x() + d.z() * d.z(),
                                                 d.x() * d.x() + d.y() * d.y());
  out.com = box.center();
  return out;
}

// Convex hull of one collision piece, its points expressed relative to the link's centre of mass.
btConvexHullShape* hull_shape(const Mesh& piece, const Eigen::Vector3d& com, double margin) {
  std::vector<float> coords;
  coords.reserve(piece.vertices.size() * 3);
  for (const auto& v : piece.vertices)
    for (int k = 0; k < 3; ++k) coords.push_back(float(double(v[k]) - com[k]));
  btConvexHullComputer hull;
  hull.compute(coords.data(), int(3 * sizeof(float)), int(piece.vertices.size()), 0.0f, 0.0f);
  auto* shape = new btConvexHullShape();
  if (hull.vertices.size() > 0) {
    for (int i = 0; i < hull.vertices.size(); ++i) shape->addPoint(hull.vertices[i], false);
  } else {  // hull computation failed (e.g. collinear points): keep the raw points
    for (size_t i = 0; i < piece.vertices.size(); ++i)
      shape->addPoint(btVector3(coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]), false);
  }
  shape->recalcLocalAabb();
  shape->setMargin(btScalar(margin));
  return shape;
}

}  // namespace

struct Simulation::Impl {
  ArticulatedObject obj;
  SimConfig cfg;

  // Bullet link index of every object link (-1 = the fixed base, i.e. root_link) and of every joint's child.
  std::vector<int> mb_index_of_link, mb_index_of_joint;
  std::vector<int> link_of_mb_index;
  std::vector<LinkInertia> inertia;  // per object link

  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> joint_constraints;  // limits and friction motors
  std::vector<std::unique_ptr<btMultiBodyPoint2Point>> holds;

  Impl(const ArticulatedObject& object, const SimConfig& config) : obj(object), cfg(config) {
    if (obj.links.empty()) throw std::invalid_argument("Simulation: object '" + obj.id + "' has no links");
    order_links();
    inertia.reserve(obj.links.size());
    for (const auto& link : obj.links) inertia.push_back(box_inertia(link, cfg));
    add_armature();

    collision_config = std::make_unique<btDefaultCollisionConfiguration>();
    dispatcher = std::make_unique<btCollisionDispatcher>(collision_config.get());
    broadphase = std::make_unique<btDbvtBroadphase>();
    solver = std::make_unique<btMultiBodyConstraintSolver>();
    world = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher.get(), broadphase.get(), solver.get(),
                                                       collision_config.get());
    world->setGravity(btVector3(0, 0, 0));  // SPEC §9: only the push moves the object
    world->getSolverInfo().m_numIterations = cfg.solver_iterations;
    build_body();
    add_colliders();
    add_joint_constraints();
    refresh_kinematics();
  }

  ~Impl() {
    release_all_holds();
    for (auto& c : joint_constraints) world->removeMultiBodyConstraint(c.get());
    for (auto& c : colliders) world->removeCollisionObject(c.get());
    if (body) world->removeMultiBody(body.get());
  }

  // Bullet needs parents before children: number the joints in topological order (the loader already stores
  // them so; objects built in code may not be).
  void order_links() {
    const int n_links = int(obj.links.size());
    mb_index_of_link.assign(n_links, -2);
    mb_index_of_joint.assign(obj.joints.size(), -1);
    mb_index_of_link.at(obj.root_link) = -1;
    for (size_t placed = 0; placed < obj.joints.size();) {
      const size_t before = placed;
      for (size_t j = 0; j < obj.joints.size(); ++j) {
        const Joint& joint = obj.joints[j];
        if (mb_index_of_joint[j] >= 0 || joint.parent_link < 0 || joint.parent_link >= n_links ||
            mb_index_of_link[joint.parent_link] == -2)
          continue;
        if (joint.child_link < 0 || joint.child_link >= n_links || mb_index_of_link[joint.child_link] != -2)
          throw std::invalid_argument("Simulation: object '" + obj.id + "' joint '" + joint.name +
                                      "' has a bad or repeated child link");
        mb_index_of_joint[j] = int(placed);
        mb_index_of_link[joint.child_link] = int(placed);
        link_of_mb_index.push_back(joint.child_link);
        ++placed;
      }
      if (placed == before)
        throw std::invalid_argument("Simulation: object '" + obj.id + "' joints do not form a tree below its root");
    }
    for (int l = 0; l < n_links; ++l)
      if (mb_index_of_link[l] == -2)
        throw std::invalid_argument("Simulation: object '" + obj.id + "' link '" + obj.links[l].name +
                                    "' is not connected to the root");
  }

  // True when `link` is `ancestor` or below it.
  bool in_subtree(int link, int ancestor) const {
    for (int l = link; l >= 0;) {
      if (l == ancestor) return true;
      const int j = obj.links[l].parent_joint;
      if (j < 0) return false;
      l = obj.joints[j].parent_link;
    }
    return false;
  }

  // Inertia of joint j's subtree about the joint axis at the rest state (other joints locked), or its mass for a
  // prismatic joint; also returns the child link's own share.
  std::pair<double, double> joint_inertia(size_t j, const std::vector<Eigen::Isometry3d>& rest) const {
    const Joint& joint = obj.joints[j];
    const Eigen::Isometry3d frame = rest[joint.parent_link] * joint.origin;
    const Eigen::Vector3d axis = (frame.linear() * joint.axis).normalized(), pivot = frame.translation();
    double total = 0, child = 0;
    for (size_t l = 0; l < obj.links.size(); ++l) {
      if (!in_subtree(int(l), joint.child_link)) continue;
      const LinkInertia& li = inertia[l];
      double share = li.mass;
      if (joint.type == JointType::Revolute) {
        const Eigen::Vector3d a_local = rest[l].linear().transpose() * axis;
        const Eigen::Vector3d r = rest[l] * li.com - pivot;
        share = li.diagonal.dot(a_local.cwiseAbs2()) + li.mass * r.cross(axis).squaredNorm();
      }
      total += share;
      if (int(l) == joint.child_link) child = share;
    }
    return {total, child};
  }

  // See SimConfig::armature_factor. Leaves first, so a parent's subtree sees its children's final masses.
  void add_armature() {
    const double minimum = cfg.armature_factor * cfg.joint_damping * cfg.time_step;
    if (!(minimum > 0)) return;
    std::vector<int> placed(obj.joints.size());
    for (size_t j = 0; j < obj.joints.size(); ++j) placed[mb_index_of_joint[j]] = int(j);
    const std::vector<Eigen::Isometry3d> rest = datagen::link_poses(obj, rest_state(obj));
    for (auto it = placed.rbegin(); it != placed.rend(); ++it) {
      const size_t j = size_t(*it);
      if (!obj.joints[j].movable()) continue;
      const auto [total, child] = joint_inertia(j, rest);
      if (total >= minimum) continue;
      LinkInertia& li = inertia[obj.joints[j].child_link];
      const double factor = child > 0 ? (minimum - (total - child)) / child : minimum / std::max(total, 1e-12);
      li.mass *= factor;
      li.diagonal *= factor;
    }
  }

  // Bullet link frames sit at each link's centre of mass with the link frame's orientation; the offsets below
  // follow Bullet's own URDF importer (URDF2Bullet) with a pure-translation inertial frame.
  void build_body() {
    const int n = int(obj.joints.size());
    body = std::make_unique<btMultiBody>(n, 0.0f, btVector3(0, 0, 0), /*fixedBase=*/true, /*canSleep=*/false);
    body->setBaseWorldTransform(btTransform(btQuaternion::getIdentity(), bt(inertia[obj.root_link].com)));
    for (size_t j = 0; j < obj.joints.size(); ++j) {
      const Joint& joint = obj.joints[j];
      const int k = mb_index_of_joint[j];
      const LinkInertia& child = inertia[joint.child_link];
      const LinkInertia& parent = inertia[joint.parent_link];
      const int parent_k = mb_index_of_link[joint.parent_link];
      const btQuaternion rot_parent_to_this = bt_rotation(joint.origin.linear().transpose());
      const btVector3 parent_com_to_pivot = bt(joint.origin.translation() - parent.com);
      const btVector3 pivot_to_com = bt(child.com);
      const btVector3 mass_diag = bt(child.diagonal);
      switch (joint.type) {
        case JointType::Revolute:
          body->setupRevolute(k, btScalar(child.mass), mass_diag, parent_k, rot_parent_to_this, bt(joint.axis),
                              parent_com_to_pivot, pivot_to_com, true);
          break;
        case JointType::Prismatic:
          body->setupPrismatic(k, btScalar(child.mass), mass_diag, parent_k, rot_parent_to_this, bt(joint.axis),
                               parent_com_to_pivot, pivot_to_com, true);
          break;
        case JointType::Fixed:
          body->setupFixed(k, btScalar(child.mass), mass_diag, parent_k, rot_parent_to_this, parent_com_to_pivot,
                           pivot_to_com);
          break;
      }
    }
    body->finalizeMultiDof();
    body->setHasSelfCollision(false);
    body->setLinearDamping(0);   // damping is applied per joint (SimConfig::joint_damping)
    body->setAngularDamping(0);
    world->addMultiBody(body.get());
  }

  void add_colliders() {
    for (size_t l = 0; l < obj.links.size(); ++l) {
      const Link& link = obj.links[l];
      if (link.collision.empty()) continue;
      auto compound = std::make_unique<btCompoundShape>();
      for (const auto& piece : link.collision) {
        if (piece.vertices.empty()) continue;
        shapes.emplace_back(hull_shape(piece, inertia[l].com, cfg.collision_margin));
        compound->addChildShape(btTransform::getIdentity(), shapes.back().get());
      }
      const int k = mb_index_of_link[l];
      auto collider = std::make_unique<btMultiBodyLinkCollider>(body.get(), k);
      collider->setCollisionShape(compound.get());
      shapes.push_back(std::move(compound));
      world->addCollisionObject(collider.get(), kObjectGroup, kQueryGroup);
      if (k < 0) body->setBaseCollider(collider.get());
      else body->getLink(k).m_collider = collider.get();
      colliders.push_back(std::move(collider));
    }
  }

  void add_joint_constraints() {
    for (size_t j = 0; j < obj.joints.size(); ++j) {
      const Joint& joint = obj.joints[j];
      if (!joint.movable()) continue;
      const int k = mb_index_of_joint[j];
      if (!joint.continuous)
        joint_constraints.push_back(std::make_unique<btMultiBodyJointLimitConstraint>(
            body.get(), k, btScalar(joint.lower), btScalar(joint.upper)));
      if (cfg.joint_friction > 0)
        joint_constraints.push_back(std::make_unique<btMultiBodyJointMotor>(
            body.get(), k, 0.0f, btScalar(cfg.joint_friction * cfg.time_step)));
    }
    for (auto& c : joint_constraints) world->addMultiBodyConstraint(c.get());
  }

  // After changing joint positions by hand: Bullet's cached link transforms, colliders and broadphase.
  void refresh_kinematics() {
    btAlignedObjectArray<btQuaternion> world_to_local;
    btAlignedObjectArray<btVector3> local_origin;
    body->forwardKinematics(world_to_local, local_origin);
    body->updateCollisionObjectWorldTransforms(world_to_local, local_origin);
    world->updateAabbs();
  }

  std::vector<double> positions() const {
    std::vector<double> q(obj.joints.size(), 0.0);
    for (size_t j = 0; j < obj.joints.size(); ++j)
      if (obj.joints[j].movable()) q[j] = body->getJointPos(mb_index_of_joint[j]);
    return q;
  }

  std::vector<Eigen::Isometry3d> poses() const { return datagen::link_poses(obj, positions()); }

  void release_all_holds() {
    for (auto& h : holds) world->removeMultiBodyConstraint(h.get());
    holds.clear();
  }

  int link_at(const Eigen::Vector3d& point, const char* action) const {
    const SurfacePoint s = datagen::nearest_surface(obj, poses(), point);
    if (s.link < 0) throw std::invalid_argument(std::string("Simulation::") + action + ": object has no surface");
    if (s.distance > cfg.max_contact_distance)
      throw std::invalid_argument(std::string("Simulation::") + action + ": point is " + std::to_string(s.distance) +
                                  " from the nearest surface (max_contact_distance " +
                                  std::to_string(cfg.max_contact_distance) + ")");
    return s.link;
  }

  void check_link(int link, const char* action) const {
    if (link < 0 || link >= int(obj.links.size()))
      throw std::invalid_argument(std::string("Simulation::") + action + ": no link " + std::to_string(link));
  }

  // One Bullet step; `force` (world) acts at `local_point` (link frame) of `pushed_link` when pushed_link >= 0.
  void single_step(int pushed_link, const Eigen::Vector3d& local_point, const Eigen::Vector3d& force) {
    body->clearForcesAndTorques();
    if (pushed_link >= 0 && mb_index_of_link[pushed_link] >= 0) {
      const Eigen::Isometry3d pose = poses()[pushed_link];
      const Eigen::Vector3d p = pose * local_point, com = pose * inertia[pushed_link].com;
      const int k = mb_index_of_link[pushed_link];
      body->addLinkForce(k, bt(force));
      body->addLinkTorque(k, bt((p - com).cross(force)));
    }
    for (size_t j = 0; j < obj.joints.size(); ++j) {
      if (!obj.joints[j].movable()) continue;
      const int k = mb_index_of_joint[j];
      body->addJointTorque(k, btScalar(-cfg.joint_damping * body->getJointVel(k)));
    }
    world->stepSimulation(btScalar(cfg.time_step), 0, btScalar(cfg.time_step));
  }

  void zero_velocities() {
    for (size_t j = 0; j < obj.joints.size(); ++j)
      if (obj.joints[j].movable()) body->setJointVel(mb_index_of_joint[j], 0);
  }
};

Simulation::Simulation(const ArticulatedObject& object, const SimConfig& config)
    : impl_(std::make_unique<Impl>(object, config)) {}
Simulation::~Simulation() = default;

const ArticulatedObject& Simulation::object() const { return impl_->obj; }
const SimConfig& Simulation::config() const { return impl_->cfg; }

void Simulation::set_joint_positions(const std::vector<double>& q) {
  const auto& obj = impl_->obj;
  if (q.size() != obj.joints.size())
    throw std::invalid_argument("Simulation::set_joint_positions: object '" + obj.id + "' has " +
                                std::to_string(obj.joints.size()) + " joints, got " + std::to_string(q.size()));
  impl_->release_all_holds();
  for (size_t j = 0; j < obj.joints.size(); ++j) {
    if (!obj.joints[j].movable()) continue;
    const int k = impl_->mb_index_of_joint[j];
    impl_->body->setJointPos(k, btScalar(q[j]));
    impl_->body->setJointVel(k, 0);
  }
  impl_->refresh_kinematics();
}

std::vector<double> Simulation::joint_positions() const { return impl_->positions(); }

std::vector<double> Simulation::joint_velocities() const {
  const auto& obj = impl_->obj;
  std::vector<double> v(obj.joints.size(), 0.0);
  for (size_t j = 0; j < obj.joints.size(); ++j)
    if (obj.joints[j].movable()) v[j] = impl_->body->getJointVel(impl_->mb_index_of_joint[j]);
  return v;
}

std::vector<Eigen::Isometry3d> Simulation::link_poses() const { return impl_->poses(); }

SurfacePoint Simulation::nearest_surface(const Eigen::Vector3d& world_point) const {
  return datagen::nearest_surface(impl_->obj, impl_->poses(), world_point);
}

std::optional<RayHit> Simulation::ray_test(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  btCollisionWorld::ClosestRayResultCallback hit(bt(from), bt(to));
  hit.m_collisionFilterGroup = kQueryGroup;
  hit.m_collisionFilterMask = kObjectGroup;
  impl_->world->rayTest(bt(from), bt(to), hit);
  if (!hit.hasHit()) return std::nullopt;
  const auto* collider = btMultiBodyLinkCollider::upcast(hit.m_collisionObject);
  if (!collider) return std::nullopt;
  RayHit out;
  out.link = collider->m_link < 0 ? impl_->obj.root_link : impl_->link_of_mb_index[collider->m_link];
  out.point = eig(hit.m_hitPointWorld);
  out.normal = eig(hit.m_hitNormalWorld);
  return out;
}

int Simulation::hold(const Eigen::Vector3d& point) {
  const int link = impl_->link_at(point, "hold");
  hold(link, point);
  return link;
}

void Simulation::hold(int link, const Eigen::Vector3d& point) {
  impl_->check_link(link, "hold");
  const int k = impl_->mb_index_of_link[link];
  if (k < 0) return;  // the base is fixed already
  const Eigen::Isometry3d pose = impl_->poses()[link];
  const Eigen::Vector3d pivot_in_com_frame = pose.inverse() * point - impl_->inertia[link].com;
  auto p2p = std::make_unique<btMultiBodyPoint2Point>(impl_->body.get(), k, nullptr, bt(pivot_in_com_frame),
                                                      bt(point));
  p2p->setMaxAppliedImpulse(btScalar(impl_->cfg.hold_max_impulse));
  impl_->world->addMultiBodyConstraint(p2p.get());
  impl_->holds.push_back(std::move(p2p));
}

void Simulation::release_holds() { impl_->release_all_holds(); }
int Simulation::num_holds() const { return int(impl_->holds.size()); }

PushResult Simulation::push(const Eigen::Vector3d& point, const Eigen::Vector3d& direction) {
  return push(impl_->link_at(point, "push"), point, direction);
}

PushResult Simulation::push(int link, const Eigen::Vector3d& point, const Eigen::Vector3d& direction) {
  impl_->check_link(link, "push");
  if (!(direction.norm() > 1e-12) || !direction.allFinite())
    throw std::invalid_argument("Simulation::push: push direction is zero or not finite");
  const SimConfig& cfg = impl_->cfg;
  const Eigen::Vector3d force = cfg.push_force * direction.normalized();
  const Eigen::Vector3d local_point = impl_->poses()[link].inverse() * point;  // the pushed material point
  const std::vector<double> before = joint_positions();
  for (int s = 0; s < cfg.push_steps; ++s) impl_->single_step(link, local_point, force);
  for (int s = 0; s < cfg.settle_steps; ++s) impl_->single_step(-1, local_point, force);
  impl_->zero_velocities();
  impl_->refresh_kinematics();

  PushResult result;
  result.link = link;
  const std::vector<double> after = joint_positions();
  result.dq.resize(after.size());
  for (size_t j = 0; j < after.size(); ++j) {
    const Joint& joint = impl_->obj.joints[j];
    result.dq[j] = after[j] - before[j];
    if (!joint.movable()) continue;
    const double threshold = joint.type == JointType::Revolute ? cfg.moved_revolute : cfg.moved_prismatic;
    if (std::abs(result.dq[j]) > threshold) {
      result.moved_joints.push_back(int(j));
      result.moved_links.push_back(joint.child_link);
    }
  }
  return result;
}

void Simulation::step(int n) {
  for (int s = 0; s < n; ++s) impl_->single_step(-1, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
}

}  // namespace sfa::datagen
