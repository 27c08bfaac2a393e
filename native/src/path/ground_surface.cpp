#include "walktune/path/ground_surface.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "walktune/error.h"

namespace walktune {
namespace {

// Barycentric tolerance: a cast exactly on an edge shared by two triangles hits both, never neither.
constexpr double kEdge = 1e-9;
// The grid holds about this many triangles per cell on average, and at most this many cells a side.
constexpr double kTrianglesPerCell = 2.0;
constexpr int kMaxCellsPerSide = 1024;

}  // namespace

GroundSurface GroundSurface::FromMesh(const std::vector<Eigen::Vector3d>& vertices,
                                      const std::vector<std::array<int, 3>>& triangles, const std::string& source) {
  for (size_t i = 0; i < vertices.size(); ++i)
    if (!vertices[i].allFinite())
      throw Error(source + ": vertices[" + std::to_string(i) + "] is not a finite [x, y, z] in metres");
  if (triangles.empty()) throw Error(source + ": triangles: no triangles; give at least one");
  GroundSurface g;
  const int n = int(vertices.size());
  for (size_t t = 0; t < triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int v = triangles[t][size_t(k)];
      if (v < 0 || v >= n)
        throw Error(source + ": triangles[" + std::to_string(t) + "][" + std::to_string(k) + "] = " +
                    std::to_string(v) + " is not a vertex index (there are " + std::to_string(n) + " vertices)");
    }
    Triangle tri;
    tri.a = vertices[size_t(triangles[t][0])];
    tri.b = vertices[size_t(triangles[t][1])];
    tri.c = vertices[size_t(triangles[t][2])];
    tri.index = int(t);
    Eigen::Vector3d normal = (tri.b - tri.a).cross(tri.c - tri.a);
    const double scale = std::max({(tri.b - tri.a).squaredNorm(), (tri.c - tri.a).squaredNorm(), 1e-300});
    if (normal.norm() <= 1e-12 * scale) {
      ++g.skipped_;
      continue;
    }
    normal.normalize();
    if (normal.z() < 0.0) normal = -normal;
    tri.normal = normal;
    g.triangles_.push_back(tri);
  }
  if (g.triangles_.empty())
    throw Error(source + ": triangles: all " + std::to_string(triangles.size()) + " triangles have no area");

  Eigen::Vector4d& b = g.bounds_;
  b << 1e300, 1e300, -1e300, -1e300;
  for (const Triangle& t : g.triangles_)
    for (const Eigen::Vector3d* p : {&t.a, &t.b, &t.c}) {
      b[0] = std::min(b[0], p->x());
      b[1] = std::min(b[1], p->y());
      b[2] = std::max(b[2], p->x());
      b[3] = std::max(b[3], p->y());
    }
  const double w = std::max(b[2] - b[0], 1e-9), h = std::max(b[3] - b[1], 1e-9);
  const double cells = std::max(1.0, double(g.triangles_.size()) / kTrianglesPerCell);
  g.cell_ = std::max({std::sqrt(w * h / cells), w / kMaxCellsPerSide, h / kMaxCellsPerSide});
  g.nx_ = std::clamp(int(std::ceil(w / g.cell_)), 1, kMaxCellsPerSide);
  g.ny_ = std::clamp(int(std::ceil(h / g.cell_)), 1, kMaxCellsPerSide);

  // Two passes (count, then fill) so the cells are one flat array.
  auto range = [&](const Triangle& t, int* x0, int* y0, int* x1, int* y1) {
    const double lx = std::min({t.a.x(), t.b.x(), t.c.x()}), hx = std::max({t.a.x(), t.b.x(), t.c.x()});
    const double ly = std::min({t.a.y(), t.b.y(), t.c.y()}), hy = std::max({t.a.y(), t.b.y(), t.c.y()});
    *x0 = std::clamp(int(std::floor((lx - b[0]) / g.cell_)), 0, g.nx_ - 1);
    *x1 = std::clamp(int(std::floor((hx - b[0]) / g.cell_)), 0, g.nx_ - 1);
    *y0 = std::clamp(int(std::floor((ly - b[1]) / g.cell_)), 0, g.ny_ - 1);
    *y1 = std::clamp(int(std::floor((hy - b[1]) / g.cell_)), 0, g.ny_ - 1);
  };
  std::vector<int> count(size_t(g.nx_) * size_t(g.ny_) + 1, 0);
  for (const Triangle& t : g.triangles_) {
    int x0, y0, x1, y1;
    range(t, &x0, &y0, &x1, &y1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) ++count[size_t(y) * size_t(g.nx_) + size_t(x) + 1];
  }
  for (size_t i = 1; i < count.size(); ++i) count[i] += count[i - 1];
  g.cell_start_ = count;
  g.cell_items_.assign(size_t(count.back()), 0);
  for (size_t i = 0; i < g.triangles_.size(); ++i) {
    int x0, y0, x1, y1;
    range(g.triangles_[i], &x0, &y0, &x1, &y1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) g.cell_items_[size_t(count[size_t(y) * size_t(g.nx_) + size_t(x)]++)] = int(i);
  }
  return g;
}

GroundSurface GroundSurface::FromHeightField(const Eigen::Vector2d& origin, double cell_m,
                                             const std::vector<std::vector<double>>& heights,
                                             const std::string& source) {
  if (!origin.allFinite()) throw Error(source + ": origin is not a finite [x0, y0] in metres");
  if (!(cell_m > 0.0) || !std::isfinite(cell_m))
    throw Error(source + ": cell_m must be a positive number of metres (got " + std::to_string(cell_m) + ")");
  if (heights.size() < 2) throw Error(source + ": heights: at least 2 rows are needed");
  const size_t cols = heights[0].size();
  std::vector<Eigen::Vector3d> vertices;
  for (size_t i = 0; i < heights.size(); ++i) {
    if (heights[i].size() != cols || cols < 2)
      throw Error(source + ": heights[" + std::to_string(i) + "] holds " + std::to_string(heights[i].size()) +
                  " values; every row needs the same count, at least 2 (row 0 has " + std::to_string(cols) + ")");
    for (size_t j = 0; j < cols; ++j) {
      if (!std::isfinite(heights[i][j]))
        throw Error(source + ": heights[" + std::to_string(i) + "][" + std::to_string(j) + "] is not a finite number");
      vertices.emplace_back(origin.x() + double(j) * cell_m, origin.y() + double(i) * cell_m, heights[i][j]);
    }
  }
  std::vector<std::array<int, 3>> triangles;
  for (size_t i = 0; i + 1 < heights.size(); ++i)
    for (size_t j = 0; j + 1 < cols; ++j) {
      const int v00 = int(i * cols + j), v01 = v00 + 1, v10 = int((i + 1) * cols + j), v11 = v10 + 1;
      triangles.push_back({v00, v01, v11});
      triangles.push_back({v00, v11, v10});
    }
  return FromMesh(vertices, triangles, source);
}

GroundHit GroundSurface::Cast(const Eigen::Vector2d& p, double top) const {
  GroundHit best;
  if (nx_ == 0 || !p.allFinite()) return best;
  const Eigen::Vector4d& b = bounds_;
  if (p.x() < b[0] - kEdge || p.x() > b[2] + kEdge || p.y() < b[1] - kEdge || p.y() > b[3] + kEdge) return best;
  const int x = std::clamp(int(std::floor((p.x() - b[0]) / cell_)), 0, nx_ - 1);
  const int y = std::clamp(int(std::floor((p.y() - b[1]) / cell_)), 0, ny_ - 1);
  const size_t cell = size_t(y) * size_t(nx_) + size_t(x);
  for (int k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
    const Triangle& t = triangles_[size_t(cell_items_[size_t(k)])];
    const Eigen::Vector2d e1 = (t.b - t.a).head<2>(), e2 = (t.c - t.a).head<2>(), d = p - t.a.head<2>();
    const double det = e1.x() * e2.y() - e1.y() * e2.x();
    const double area = std::max(e1.squaredNorm(), e2.squaredNorm());
    if (std::abs(det) <= 1e-12 * area) continue;  // Vertical: a cast from above never lands on it.
    const double u = (d.x() * e2.y() - d.y() * e2.x()) / det;
    const double v = (e1.x() * d.y() - e1.y() * d.x()) / det;
    if (u < -kEdge || v < -kEdge || u + v > 1.0 + kEdge) continue;
    const double z = t.a.z() + u * (t.b.z() - t.a.z()) + v * (t.c.z() - t.a.z());
    if (z > top || (best.hit && z <= best.z)) continue;
    best.hit = true;
    best.z = z;
    best.normal = t.normal;
    best.triangle = t.index;
  }
  return best;
}

}  // namespace walktune
