// Hand-built meshes for the infer tests: an axis-aligned box and an icosphere, both closed with
// counter-clockwise faces seen from outside.
#pragma once
#include <cmath>
#include <map>
#include <utility>

#include "infer/articulated_model.h"
#include "tests/datagen_render/test_helpers.h"

namespace sfa::infer::testing {

inline TriangleMesh box_mesh(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  const datagen::Mesh box = sfa::testing::box_mesh(lo, hi, Eigen::Vector3f::Ones());  // the render tests' box
  TriangleMesh m;
  m.vertices = box.vertices;
  m.triangles = box.faces;
  return m;
}

// Icosahedron subdivided `levels` times, vertices on the sphere of `radius` around `centre`.
inline TriangleMesh icosphere(float radius, int levels, const Eigen::Vector3f& centre = Eigen::Vector3f::Zero()) {
  const float p = (1.0f + std::sqrt(5.0f)) / 2.0f;
  std::vector<Eigen::Vector3f> v = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0}, {0, -1, p}, {0, 1, p},
                                    {0, -1, -p}, {0, 1, -p}, {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  std::vector<Eigen::Vector3i> f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                                    {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (auto& x : v) x.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<Eigen::Vector3i> next;
    for (const auto& t : f) {
      const int a = midpoint(t[0], t[1]), b = midpoint(t[1], t[2]), c = midpoint(t[2], t[0]);
      next.insert(next.end(), {{t[0], a, c}, {t[1], b, a}, {t[2], c, b}, {a, b, c}});
    }
    f = std::move(next);
  }
  TriangleMesh m;
  for (const auto& x : v) m.vertices.push_back(centre + radius * x);
  m.triangles = f;
  return m;
}

}  // namespace sfa::infer::testing
