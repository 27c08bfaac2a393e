#include "walktune/library/gait_library_index.h"

#include <algorithm>

#include "gait_library_index_impl.h"

namespace walktune {

const char* LibraryShapeName(LibraryShape shape) {
  switch (shape) {
    case LibraryShape::kSingleSite: return "single_site";
    case LibraryShape::kTwoSites: return "two_sites";
    case LibraryShape::kCollinear: return "collinear";
    case LibraryShape::kTriangulated: return "triangulated";
  }
  return "unknown";
}

GaitLibraryIndex::GaitLibraryIndex() : impl_(std::make_unique<Impl>()) {}
GaitLibraryIndex::GaitLibraryIndex(GaitLibraryIndex&&) noexcept = default;
GaitLibraryIndex& GaitLibraryIndex::operator=(GaitLibraryIndex&&) noexcept = default;
GaitLibraryIndex::~GaitLibraryIndex() = default;

int GaitLibraryIndex::FindSite(int id) const {
  auto it = std::lower_bound(id_to_site_.begin(), id_to_site_.end(), std::make_pair(id, -1));
  return (it != id_to_site_.end() && it->first == id) ? it->second : -1;
}

std::vector<std::array<int, 2>> GaitLibraryIndex::Edges() const {
  std::vector<std::array<int, 2>> edges;
  if (shape_ == LibraryShape::kTriangulated) {
    const auto& dt = impl_->dt;
    edges.reserve(dt.number_of_vertices() * 3);
    for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e) {
      const int a = e->first->vertex(dt.cw(e->second))->info();
      const int b = e->first->vertex(dt.ccw(e->second))->info();
      edges.push_back({std::min(a, b), std::max(a, b)});
    }
  } else {
    for (size_t k = 1; k < impl_->line_sites.size(); ++k) {
      const int a = impl_->line_sites[k - 1], b = impl_->line_sites[k];
      edges.push_back({std::min(a, b), std::max(a, b)});
    }
  }
  std::sort(edges.begin(), edges.end());
  return edges;
}

std::vector<std::array<int, 3>> GaitLibraryIndex::Triangles() const {
  std::vector<std::array<int, 3>> triangles;
  if (shape_ != LibraryShape::kTriangulated) return triangles;
  const auto& dt = impl_->dt;
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    triangles.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  }
  return triangles;
}

std::vector<int> GaitLibraryIndex::Hull() const {
  std::vector<int> hull;
  if (shape_ != LibraryShape::kTriangulated) {
    hull.push_back(impl_->line_sites.front());
    if (impl_->line_sites.size() > 1) hull.push_back(impl_->line_sites.back());
    return hull;
  }
  const auto& dt = impl_->dt;
  auto start = dt.incident_vertices(dt.infinite_vertex()), c = start;
  do {
    hull.push_back(c->info());
  } while (++c != start);
  // The circulator's direction around the infinite vertex is an implementation detail; fix the
  // orientation by the signed area instead of relying on it.
  double area2 = 0.0;
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = sites_[size_t(hull[i])];
    const Eigen::Vector2d& b = sites_[size_t(hull[(i + 1) % hull.size()])];
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  if (area2 < 0.0) std::reverse(hull.begin(), hull.end());
  return hull;
}

}  // namespace walktune
