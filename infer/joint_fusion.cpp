#include "infer/joint_fusion.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <stdexcept>

namespace sfa::infer {
namespace {

double median(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  const size_t n = x.size();
  return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

}  // namespace

PartJoint fuse_step_joints(const std::vector<StepJoint>& steps) {
  if (steps.empty()) throw std::invalid_argument("fuse_step_joints: no step estimates");
  PartJoint j;
  j.num_estimates = static_cast<int>(steps.size());
  int prismatic = 0;
  double mean_p = 0;
  for (const StepJoint& s : steps) {
    prismatic += s.type == kPrismatic;
    mean_p += s.prismatic_probability / static_cast<double>(steps.size());
  }
  const int revolute = j.num_estimates - prismatic;
  j.type = prismatic > revolute ? kPrismatic : prismatic < revolute ? kRevolute : (mean_p > 0.5 ? kPrismatic : kRevolute);

  // Principal direction of the axes (sign-free), then every axis turned to agree with it.
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const StepJoint& s : steps) scatter += s.axis.normalized() * s.axis.normalized().transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  const Eigen::Vector3d principal = eig.eigenvectors().col(2);
  std::vector<double> ax[3];
  std::vector<double> sign(steps.size());
  for (size_t i = 0; i < steps.size(); ++i) {
    sign[i] = steps[i].axis.dot(principal) >= 0 ? 1.0 : -1.0;
    const Eigen::Vector3d a = sign[i] * steps[i].axis.normalized();
    for (int k = 0; k < 3; ++k) ax[k].push_back(a[k]);
  }
  Eigen::Vector3d axis(median(ax[0]), median(ax[1]), median(ax[2]));
  j.axis = axis.norm() > 1e-9 ? Eigen::Vector3d(axis.normalized()) : principal;

  std::vector<double> pv[3];
  for (const StepJoint& s : steps) {
    const Eigen::Vector3d foot = j.type == kRevolute ? Eigen::Vector3d(s.pivot - s.pivot.dot(j.axis) * j.axis) : s.pivot;
    for (int k = 0; k < 3; ++k) pv[k].push_back(foot[k]);
  }
  j.pivot = Eigen::Vector3d(median(pv[0]), median(pv[1]), median(pv[2]));

  // Joint coordinate after each step, relative to the start; the final state is zero of the exported joint.
  std::vector<double> q{0.0};
  for (size_t i = 0; i < steps.size(); ++i) q.push_back(q.back() + sign[i] * steps[i].amount);
  const double final_q = q.back();
  j.motion = final_q;
  j.observed_lower = 0;
  j.observed_upper = 0;
  for (double x : q) {
    j.observed_lower = std::min(j.observed_lower, x - final_q);
    j.observed_upper = std::max(j.observed_upper, x - final_q);
  }
  return j;
}

}  // namespace sfa::infer
