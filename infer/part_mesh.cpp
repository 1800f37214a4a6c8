#include "infer/part_mesh.h"

#include <vtkCellArray.h>
#include <vtkCleanPolyData.h>
#include <vtkFloatArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <Eigen/Geometry>  // cross()

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace sfa::infer {
namespace {

// Triangle components by shared vertices (union-find), each component's area, and the mesh without the components
// whose area is below `fraction` of the largest one's; unused vertices are dropped.
TriangleMesh drop_islands(const TriangleMesh& mesh, double fraction) {
  const int nv = static_cast<int>(mesh.vertices.size());
  std::vector<int> parent(nv);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& t : mesh.triangles) {
    parent[find(t[1])] = find(t[0]);
    parent[find(t[2])] = find(t[0]);
  }
  std::vector<double> area(nv, 0.0);
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>(), b = mesh.vertices[t[1]].cast<double>(),
                          c = mesh.vertices[t[2]].cast<double>();
    area[find(t[0])] += 0.5 * (b - a).cross(c - a).norm();
  }
  const double largest = *std::max_element(area.begin(), area.end());
  TriangleMesh out;
  std::vector<int> remap(nv, -1);
  for (const auto& t : mesh.triangles) {
    if (area[find(t[0])] < fraction * largest) continue;
    Eigen::Vector3i u;
    for (int c = 0; c < 3; ++c) {
      int& r = remap[t[c]];
      if (r < 0) {
        r = static_cast<int>(out.vertices.size());
        out.vertices.push_back(mesh.vertices[t[c]]);
      }
      u[c] = r;
    }
    out.triangles.push_back(u);
  }
  return out;
}

}  // namespace

TriangleMesh extract_part_mesh(const float* part_probability, const models::VoxelGrid& grid,
                               const PartMeshConfig& config) {
  if (config.upsample < 1)
    throw std::invalid_argument("part mesh: upsample must be >= 1, got " + std::to_string(config.upsample));
  if (!part_probability) throw std::invalid_argument("part mesh: no probability volume given");
  if (!(config.min_island_area_fraction >= 0.0 && config.min_island_area_fraction <= 1.0))
    throw std::invalid_argument("part mesh: min_island_area_fraction must lie in [0, 1]");
  if (!(config.iso_level > 0.0f && config.iso_level < 1.0f))
    throw std::invalid_argument("part mesh: iso_level must lie in (0, 1), got " + std::to_string(config.iso_level));
  if (grid.resolution < 1 || !(grid.extent > 0) || !std::isfinite(grid.min[0] + grid.min[1] + grid.min[2]))
    throw std::invalid_argument("part mesh: invalid voxel grid (resolution " + std::to_string(grid.resolution) + ")");
  const int64_t v = grid.resolution;
  const int64_t n = v * v * v;
  const float iso = config.iso_level;

  // Ĥ = 1 − H; the voxels inside the part (Ĥ <= iso) and their bounding box.
  std::array<int64_t, 3> lo{v, v, v}, hi{-1, -1, -1};
  for (int64_t idx = 0; idx < n; ++idx) {
    const float h = part_probability[idx];
    if (!std::isfinite(h)) throw std::invalid_argument("part mesh: non-finite probability at voxel " + std::to_string(idx));
    if (1.0f - h > iso) continue;
    const std::array<int64_t, 3> ijk{idx / (v * v), (idx / v) % v, idx % v};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], ijk[a]);
      hi[a] = std::max(hi[a], ijk[a]);
    }
  }
  if (hi[0] < 0) return {};

  // The crop [lo-1, hi+1] holds every cell the surface passes through; indices outside the grid are one voxel of
  // padding with Ĥ = 1 (outside), so surfaces touching the grid border still close.
  const int f = config.upsample;
  std::array<int64_t, 3> coarse{}, fine{};
  for (int a = 0; a < 3; ++a) {
    coarse[a] = hi[a] - lo[a] + 3;
    fine[a] = (coarse[a] - 1) * f + 1;
  }
  auto h_hat = [&](int64_t i, int64_t j, int64_t k) -> float {
    i += lo[0] - 1, j += lo[1] - 1, k += lo[2] - 1;
    if (i < 0 || j < 0 || k < 0 || i >= v || j >= v || k >= v) return 1.0f;
    return 1.0f - part_probability[(i * v + j) * v + k];
  };
  std::vector<float> coarse_values(static_cast<size_t>(coarse[0] * coarse[1] * coarse[2]));
  for (int64_t i = 0; i < coarse[0]; ++i)
    for (int64_t j = 0; j < coarse[1]; ++j)
      for (int64_t k = 0; k < coarse[2]; ++k) coarse_values[(i * coarse[1] + j) * coarse[2] + k] = h_hat(i, j, k);

  // Trilinear upsampling between voxel centres: fine sample s lies at coarse coordinate s / f.
  auto split = [f](int64_t s, int64_t n_coarse, int64_t& c0, float& w) {
    c0 = std::min(s / f, n_coarse - 2);
    w = static_cast<float>(s - c0 * f) / static_cast<float>(f);
  };
  const float size = grid.voxel_size();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(static_cast<int>(fine[0]), static_cast<int>(fine[1]), static_cast<int>(fine[2]));
  image->SetSpacing(size / f, size / f, size / f);
  image->SetOrigin(grid.min[0] + (lo[0] - 0.5) * size, grid.min[1] + (lo[1] - 0.5) * size,
                   grid.min[2] + (lo[2] - 0.5) * size);
  auto scalars = vtkSmartPointer<vtkFloatArray>::New();
  scalars->SetNumberOfTuples(fine[0] * fine[1] * fine[2]);
  float* out = scalars->GetPointer(0);
  auto at = [&](int64_t i, int64_t j, int64_t k) { return coarse_values[(i * coarse[1] + j) * coarse[2] + k]; };
  // Every fine sample is independent, so any thread count gives the same volume.
#pragma omp parallel for schedule(static)
  for (int64_t z = 0; z < fine[2]; ++z) {
    int64_t k0;
    float wz;
    split(z, coarse[2], k0, wz);
    for (int64_t y = 0; y < fine[1]; ++y) {
      int64_t j0;
      float wy;
      split(y, coarse[1], j0, wy);
      for (int64_t x = 0; x < fine[0]; ++x) {  // VTK order: x fastest
        int64_t i0;
        float wx;
        split(x, coarse[0], i0, wx);
        float value = 0;
        for (int di = 0; di < 2; ++di)
          for (int dj = 0; dj < 2; ++dj)
            for (int dk = 0; dk < 2; ++dk)
              value += (di ? wx : 1 - wx) * (dj ? wy : 1 - wy) * (dk ? wz : 1 - wz) * at(i0 + di, j0 + dj, k0 + dk);
        out[(z * fine[1] + y) * fine[0] + x] = value;
      }
    }
  }
  image->GetPointData()->SetScalars(scalars);

  auto contour = vtkSmartPointer<vtkFlyingEdges3D>::New();
  contour->SetInputData(image);
  contour->SetValue(0, iso);
  contour->ComputeNormalsOff();
  contour->ComputeGradientsOff();
  contour->ComputeScalarsOff();
  // Welds coincident vertices (a sample exactly at the iso level) and turns the triangles they collapse into lines.
  auto clean = vtkSmartPointer<vtkCleanPolyData>::New();
  clean->SetInputConnection(contour->GetOutputPort());
  clean->PointMergingOn();
  clean->SetTolerance(0.0);
  clean->Update();
  vtkPolyData* poly = clean->GetOutput();

  TriangleMesh mesh;
  vtkPoints* points = poly->GetPoints();
  if (!points) return {};
  mesh.vertices.resize(points->GetNumberOfPoints());
  for (vtkIdType p = 0; p < points->GetNumberOfPoints(); ++p) {
    double xyz[3];
    points->GetPoint(p, xyz);
    mesh.vertices[p] = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]).cast<float>();
  }
  vtkCellArray* polys = poly->GetPolys();
  polys->InitTraversal();
  vtkIdType count;
  const vtkIdType* ids;
  while (polys->GetNextCell(count, ids)) {
    if (count != 3 || ids[0] == ids[1] || ids[1] == ids[2] || ids[0] == ids[2]) continue;
    // Flying edges orders a triangle clockwise seen from the side where the scalar grows, which is outside (Ĥ
    // rises away from the part): swap two corners for counter-clockwise-from-outside.
    mesh.triangles.emplace_back(static_cast<int>(ids[0]), static_cast<int>(ids[2]), static_cast<int>(ids[1]));
  }
  if (mesh.triangles.empty()) return {};
  return drop_islands(mesh, config.min_island_area_fraction);
}

}  // namespace sfa::infer
