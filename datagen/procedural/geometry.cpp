#include "datagen/procedural/geometry.h"

#include <cmath>
#include <stdexcept>

namespace sfa::datagen::procedural {
namespace {

// Flip every triangle whose normal points towards the centroid: valid because every piece is convex.
void orient_outward(Piece& p) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& v : p.vertices) c += v;
  c /= (double)p.vertices.size();
  for (auto& f : p.faces) {
    const Vec3& a = p.vertices[f[0]];
    const Vec3 n = (p.vertices[f[1]] - a).cross(p.vertices[f[2]] - a);
    const Vec3 fc = (a + p.vertices[f[1]] + p.vertices[f[2]]) / 3.0;
    if (n.dot(fc - c) < 0) std::swap(f[1], f[2]);
  }
}

void add_quad(Piece& p, int a, int b, int c, int d) {
  p.faces.push_back({a, b, c});
  p.faces.push_back({a, c, d});
}

}  // namespace

Mat3 rotation_about(const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

Piece box_piece(const Vec3& center, const Vec3& size, int material, const Mat3& rotation) {
  if (!(size.minCoeff() > 0)) throw std::logic_error("procedural box_piece: non-positive size");
  Piece p;
  p.material = material;
  for (int i = 0; i < 8; ++i) {
    const Vec3 corner((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                      (i & 4 ? 0.5 : -0.5) * size.z());
    p.vertices.push_back(center + rotation * corner);
  }
  add_quad(p, 0, 2, 6, 4);  // -x
  add_quad(p, 1, 5, 7, 3);  // +x
  add_quad(p, 0, 4, 5, 1);  // -y
  add_quad(p, 2, 3, 7, 6);  // +y
  add_quad(p, 0, 1, 3, 2);  // -z
  add_quad(p, 4, 6, 7, 5);  // +z
  orient_outward(p);
  return p;
}

Piece slab(const Vec3& lo, const Vec3& hi, int material) { return box_piece((lo + hi) / 2, hi - lo, material); }

Piece prism_piece(const Vec3& center, const Vec3& axis, double radius, double length, int segments, int material) {
  if (segments < 3 || !(radius > 0) || !(length > 0)) throw std::logic_error("procedural prism_piece: bad size");
  const Vec3 a = axis.normalized();
  // First corner along +x (or +y for an x axis) so that 4k-gons have corners on the object's axes.
  const Vec3 ref = std::abs(a.x()) < 0.9 ? Vec3(Vec3::UnitX()) : Vec3(Vec3::UnitY());
  const Vec3 u = (ref - a * a.dot(ref)).normalized(), v = a.cross(u);
  Piece p;
  p.material = material;
  for (int end = 0; end < 2; ++end)
    for (int k = 0; k < segments; ++k) {
      const double t = 2 * M_PI * k / segments;
      p.vertices.push_back(center + a * (end ? 0.5 : -0.5) * length + radius * (std::cos(t) * u + std::sin(t) * v));
    }
  for (int k = 1; k + 1 < segments; ++k) {
    p.faces.push_back({0, k, k + 1});
    p.faces.push_back({segments, segments + k, segments + k + 1});
  }
  for (int k = 0; k < segments; ++k) add_quad(p, k, (k + 1) % segments, segments + (k + 1) % segments, segments + k);
  orient_outward(p);
  return p;
}

void add_open_box(std::vector<Piece>& out, const Vec3& lo, const Vec3& hi, double wall, Face open, int material) {
  if (!((hi - lo).minCoeff() > 2 * wall)) throw std::logic_error("procedural add_open_box: walls thicker than box");
  auto has = [&](Face f) { return f != open; };
  const double z0 = lo.z() + (has(Face::NegZ) ? wall : 0), z1 = hi.z() - (has(Face::PosZ) ? wall : 0);
  const double x0 = lo.x() + (has(Face::NegX) ? wall : 0), x1 = hi.x() - (has(Face::PosX) ? wall : 0);
  if (has(Face::NegZ)) out.push_back(slab(lo, {hi.x(), hi.y(), lo.z() + wall}, material));
  if (has(Face::PosZ)) out.push_back(slab({lo.x(), lo.y(), hi.z() - wall}, hi, material));
  if (has(Face::NegX)) out.push_back(slab({lo.x(), lo.y(), z0}, {lo.x() + wall, hi.y(), z1}, material));
  if (has(Face::PosX)) out.push_back(slab({hi.x() - wall, lo.y(), z0}, {hi.x(), hi.y(), z1}, material));
  if (has(Face::NegY)) out.push_back(slab({x0, lo.y(), z0}, {x1, lo.y() + wall, z1}, material));
  if (has(Face::PosY)) out.push_back(slab({x0, hi.y() - wall, z0}, {x1, hi.y(), z1}, material));
}

void add_ring_wall(std::vector<Piece>& out, const Vec3& bottom_center, double radius, double wall, double height,
                   int segments, int material) {
  const double mid = radius - wall / 2;
  const double width = 2 * radius * std::tan(M_PI / segments);  // outer faces of neighbours meet edge to edge
  for (int k = 0; k < segments; ++k) {
    const double t = 2 * M_PI * (k + 0.5) / segments;
    const Mat3 r = rotation_about(Vec3::UnitZ(), t);  // local x = radial, y = tangential
    out.push_back(box_piece(bottom_center + Vec3(mid * std::cos(t), mid * std::sin(t), height / 2),
                            {wall, width, height}, material, r));
  }
}

}  // namespace sfa::datagen::procedural
