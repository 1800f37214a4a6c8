// Parameters of the Bullet simulation of one object. Units: lengths in the normalised unit of SPEC §2 (the object
// fits [-1,1]^3), time in seconds, mass in "mass units" (density x normalised volume). Only ratios matter: the
// defaults make a push quasi-static (joint damping dominates inertia for ordinary parts), so a part moves roughly
// at force x lever / damping while pushed and stops within the settle window.
#pragma once

namespace sfa::datagen {

struct SimConfig {
  double time_step = 1.0 / 240.0;   // s per Bullet step (PyBullet's default)
  int solver_iterations = 50;       // constraint solver iterations (holds and limits stay stiff)

  // Mass and inertia of a link: a solid box, its link-frame bounding box (collision meshes, else visual), each
  // side clamped up to min_box_side so thin parts (a scissors blade, a lid) keep a usable inertia.
  double density = 1.0;
  double min_box_side = 0.02;
  double helper_mass = 1e-3;        // links without geometry (PartNet's link_N_helper) get this mass

  // Joint damping: generalised force -joint_damping * qdot (per rad/s for revolute, per unit/s for prismatic).
  // Applied explicitly each step, which is stable only while joint_damping * time_step / inertia < 2; so each
  // joint's inertia (its subtree's, about its axis, or its subtree's mass for prismatic) is raised to at least
  // armature_factor * joint_damping * time_step by making its child link heavier, like MuJoCo's armature. That only
  // shortens nothing-but-tiny parts' time constants; the quasi-static speed force x lever / damping is unchanged.
  double joint_damping = 2.0;
  double armature_factor = 2.0;
  // Joint friction: a zero-velocity btMultiBodyJointMotor whose impulse is capped at joint_friction * time_step,
  // i.e. at most this much torque / force; keeps parts from creeping once the push stops.
  double joint_friction = 0.005;

  // Push action: a force of push_force along the push direction at the push point, for push_steps steps, then
  // settle_steps steps without force; joint velocities are zeroed afterwards (the object has settled).
  // Quasi-static rule of thumb: a push moves a joint by about push_force * lever * push_steps * time_step /
  // joint_damping = 0.5 * lever rad (revolute, lever = distance of the push line from the axis) or 0.5 units
  // (prismatic, along the axis), capped by the limits; so parts pushed at >= 0.2 from their axis count as moved.
  double push_force = 2.0;
  int push_steps = 120;             // 0.5 s
  int settle_steps = 240;           // 1 s

  // A joint "moved" when |dq| exceeds these (UMPNet's PartNet-Mobility thresholds, SPEC §3).
  double moved_revolute = 0.1;      // rad
  double moved_prismatic = 0.05;    // normalised units

  double hold_max_impulse = 1e4;    // per step; large so a hold does not give way to the push
  // hold(point)/push(point): the point must lie within this distance of some link surface.
  double max_contact_distance = 0.1;
  double collision_margin = 0.002;  // convex hull margin (Bullet's default 0.04 is 2% of the whole object)
};

}  // namespace sfa::datagen
