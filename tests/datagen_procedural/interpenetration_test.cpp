// Parts of procedural objects do not pass through each other: every convex collision piece of one link is
// checked against every piece of the other links with Bullet's GJK/EPA (the same convex pieces the simulator
// uses), at rest, with each joint moved alone over its range, and with all joints open.
#include <gtest/gtest.h>

#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "datagen/objects/kinematics.h"
#include "datagen/objects/load_object.h"
#include "datagen/procedural/categories.h"

namespace sfa::datagen {
namespace {
namespace fs = std::filesystem;

struct WorldPiece {
  int link;
  Eigen::AlignedBox3d box;
  std::unique_ptr<btConvexHullShape> shape;
};

std::vector<WorldPiece> world_pieces(const ArticulatedObject& obj, const std::vector<double>& q) {
  const auto poses = link_poses(obj, q);
  std::vector<WorldPiece> out;
  for (size_t l = 0; l < obj.links.size(); ++l)
    for (const Mesh& m : obj.links[l].collision) {
      WorldPiece p{(int)l, {}, std::make_unique<btConvexHullShape>()};
      for (const auto& v : m.vertices) {
        const Eigen::Vector3d w = poses[l] * v.cast<double>();
        p.box.extend(w);
        p.shape->addPoint(btVector3((btScalar)w.x(), (btScalar)w.y(), (btScalar)w.z()), false);
      }
      p.shape->recalcLocalAabb();
      p.shape->setMargin(0);
      out.push_back(std::move(p));
    }
  return out;
}

// Signed distance between two convex pieces (negative = penetration depth).
double signed_distance(const btConvexHullShape& a, const btConvexHullShape& b) {
  btVoronoiSimplexSolver simplex;
  btGjkEpaPenetrationDepthSolver epa;
  btGjkPairDetector gjk(&a, &b, &simplex, &epa);
  btGjkPairDetector::ClosestPointInput in;
  in.m_transformA.setIdentity();
  in.m_transformB.setIdentity();
  btPointCollector out;
  gjk.getClosestPoints(in, out, nullptr);
  return out.m_hasResult ? out.m_distance : 1e9;
}

std::map<std::string, std::string> link_labels(const fs::path& semantics) {
  std::ifstream in(semantics);
  std::map<std::string, std::string> out;
  std::string link, kind, label;
  while (in >> link >> kind >> label) out[link] = label;
  return out;
}

TEST(ProceduralInterpenetration, NoTwoPartsOverlapAtAnySampledState) {
  // 1e-3 of the normalised cube (2 units): touching faces are allowed, Bullet's float GJK is noisier than that.
  const double tolerance = 1e-3;
  const fs::path root = fs::temp_directory_path() / ("sfa_procedural_overlap_" + std::to_string(::getpid()));
  fs::remove_all(root);
  int checked_pairs = 0;
  for (const auto& info : procedural::categories()) {
    for (int seed = 0; seed < 10; ++seed) {
      SCOPED_TRACE(info.name + " seed " + std::to_string(seed));
      const fs::path dir = procedural::generate_object(info.name, seed, root, true);
      const ArticulatedObject obj = load_object(dir);
      const auto labels = link_labels(dir / "semantics.txt");
      auto label_of = [&](int l) { return labels.count(obj.links[l].name) ? labels.at(obj.links[l].name) : ""; };
      // Known exception (as in PartNet-Mobility): a dishwasher rack slides out through where the door is.
      auto exempt = [&](int a, int b) {
        return info.name == "Dishwasher" && ((label_of(a) == "rack" && label_of(b) == "door") ||
                                             (label_of(a) == "door" && label_of(b) == "rack"));
      };
      const std::vector<double> rest = rest_state(obj);
      std::vector<std::vector<double>> states = {rest};
      for (int j : obj.movable_joints())
        for (double f : {0.25, 0.5, 0.75, 1.0}) {
          std::vector<double> q = rest;
          q[j] = obj.joints[j].upper * f + obj.joints[j].lower * (1 - f);
          states.push_back(q);
        }
      std::vector<double> open = rest;
      for (int j : obj.movable_joints()) open[j] = obj.joints[j].upper;
      states.push_back(open);
      for (size_t si = 0; si < states.size(); ++si) {
        const auto& q = states[si];
        const auto pieces = world_pieces(obj, q);
        for (size_t a = 0; a < pieces.size(); ++a)
          for (size_t b = a + 1; b < pieces.size(); ++b) {
            if (pieces[a].link == pieces[b].link || exempt(pieces[a].link, pieces[b].link)) continue;
            const Eigen::AlignedBox3d ba = pieces[a].box, bb = pieces[b].box;
            if ((ba.min().array() > bb.max().array() + tolerance).any() ||
                (bb.min().array() > ba.max().array() + tolerance).any())
              continue;
            ++checked_pairs;
            const double d = signed_distance(*pieces[a].shape, *pieces[b].shape);
            EXPECT_GT(d, -tolerance) << obj.links[pieces[a].link].name << " (" << label_of(pieces[a].link) << ") vs "
                                     << obj.links[pieces[b].link].name << " (" << label_of(pieces[b].link)
                                     << ") penetrate by " << -d << " in state " << si << " (0 = rest, last = all open)"
                                     << "; boxes " << ba.min().transpose() << " / " << ba.max().transpose() << " and "
                                     << bb.min().transpose() << " / " << bb.max().transpose();
          }
      }
    }
  }
  EXPECT_GT(checked_pairs, 1000);  // the AABB pre-filter leaves real work for GJK
  fs::remove_all(root);
}

}  // namespace
}  // namespace sfa::datagen
