#include "datagen/objects/primitive_mesh.h"

#include <cmath>

namespace sfa::datagen {

namespace {

void add_face(Mesh& m, int a, int b, int c, const Eigen::Vector3f& color) {
  m.faces.emplace_back(a, b, c);
  m.face_colors.push_back(color);
}

}  // namespace

Mesh box_mesh(const Eigen::Vector3d& size, const Eigen::Vector3f& color) {
  Mesh m;
  const Eigen::Vector3d h = size / 2;
  for (int i = 0; i < 8; ++i)  // bit 0: +x, bit 1: +y, bit 2: +z
    m.vertices.emplace_back(float(i & 1 ? h.x() : -h.x()), float(i & 2 ? h.y() : -h.y()), float(i & 4 ? h.z() : -h.z()));
  // Each face as a quad a b c d, counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    add_face(m, q[0], q[1], q[2], color);
    add_face(m, q[0], q[2], q[3], color);
  }
  return m;
}

Mesh cylinder_mesh(double radius, double length, const Eigen::Vector3f& color, int segments) {
  Mesh m;
  const double z = length / 2;
  for (int side = 0; side < 2; ++side)  // ring 0 at -z, ring 1 at +z
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * M_PI * s / segments;
      m.vertices.emplace_back(float(radius * std::cos(a)), float(radius * std::sin(a)), float(side ? z : -z));
    }
  const int bottom = 2 * segments, top = bottom + 1;
  m.vertices.emplace_back(0.0f, 0.0f, float(-z));
  m.vertices.emplace_back(0.0f, 0.0f, float(z));
  for (int s = 0; s < segments; ++s) {
    const int s1 = (s + 1) % segments;
    add_face(m, s, s1, segments + s1, color);  // side quad, outward
    add_face(m, s, segments + s1, segments + s, color);
    add_face(m, bottom, s1, s, color);                  // bottom cap seen from -z
    add_face(m, top, segments + s, segments + s1, color);  // top cap seen from +z
  }
  return m;
}

Mesh sphere_mesh(double radius, const Eigen::Vector3f& color, int slices, int stacks) {
  Mesh m;
  m.vertices.emplace_back(0.0f, 0.0f, float(radius));  // north pole
  for (int r = 1; r < stacks; ++r) {
    const double polar = M_PI * r / stacks;
    for (int s = 0; s < slices; ++s) {
      const double a = 2 * M_PI * s / slices;
      m.vertices.emplace_back(float(radius * std::sin(polar) * std::cos(a)),
                              float(radius * std::sin(polar) * std::sin(a)), float(radius * std::cos(polar)));
    }
  }
  const int south = int(m.vertices.size());
  m.vertices.emplace_back(0.0f, 0.0f, float(-radius));
  const auto ring = [&](int r, int s) { return 1 + (r - 1) * slices + (s % slices); };  // r in 1..stacks-1
  for (int s = 0; s < slices; ++s) {
    add_face(m, 0, ring(1, s), ring(1, s + 1), color);
    for (int r = 1; r + 1 < stacks; ++r) {
      add_face(m, ring(r, s), ring(r + 1, s), ring(r + 1, s + 1), color);
      add_face(m, ring(r, s), ring(r + 1, s + 1), ring(r, s + 1), color);
    }
    add_face(m, south, ring(stacks - 1, s + 1), ring(stacks - 1, s), color);
  }
  return m;
}

}  // namespace sfa::datagen
