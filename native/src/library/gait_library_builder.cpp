#include <algorithm>
#include <cmath>
#include <numeric>

#include "gait_library_index_impl.h"
#include "walktune/error.h"
#include "walktune/library/gait_library_index.h"

namespace walktune {

namespace {

using library_internal::Delaunay;
using library_internal::FaceHandle;
using library_internal::Point;

struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(int n) : parent(static_cast<size_t>(n)) { std::iota(parent.begin(), parent.end(), 0); }
  int Find(int i) {
    while (parent[size_t(i)] != i) {
      parent[size_t(i)] = parent[size_t(parent[size_t(i)])];
      i = parent[size_t(i)];
    }
    return i;
  }
  void Union(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent[size_t(std::max(a, b))] = std::min(a, b);
  }
};

SiteNormalization ComputeNormalization(const RawGaitLibrary& raw, double min_axis_scale) {
  const double n = double(raw.samples.size());
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const RawGaitSample& s : raw.samples) mean += Eigen::Vector2d(s.step_length, s.step_height);
  mean /= n;
  Eigen::Vector2d var = Eigen::Vector2d::Zero();
  for (const RawGaitSample& s : raw.samples) {
    const Eigen::Vector2d d = Eigen::Vector2d(s.step_length, s.step_height) - mean;
    var += d.cwiseProduct(d);
  }
  var /= n;
  SiteNormalization out;
  out.center = mean;
  out.scale = Eigen::Vector2d(std::max(std::sqrt(var.x()), min_axis_scale),
                              std::max(std::sqrt(var.y()), min_axis_scale));
  return out;
}

// Groups samples whose normalised sites are within merge_distance, transitively (single linkage), so
// the result does not depend on the input order. A sweep along x keeps it near-linear for spread data.
std::vector<int> ClusterSites(const std::vector<Eigen::Vector2d>& p, double merge_distance) {
  const int n = int(p.size());
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return p[size_t(a)].x() < p[size_t(b)].x(); });
  DisjointSets sets(n);
  const double d2 = merge_distance * merge_distance;
  for (int a = 0; a < n; ++a) {
    const Eigen::Vector2d& pa = p[size_t(order[size_t(a)])];
    for (int b = a + 1; b < n; ++b) {
      const Eigen::Vector2d& pb = p[size_t(order[size_t(b)])];
      if (pb.x() - pa.x() > merge_distance) break;
      if ((pb - pa).squaredNorm() <= d2) sets.Union(order[size_t(a)], order[size_t(b)]);
    }
  }
  std::vector<int> root(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) root[size_t(i)] = sets.Find(i);
  return root;
}

void BuildLine(GaitLibraryIndex::Impl& impl) {
  const std::vector<Eigen::Vector2d>& p = impl.normalized;
  auto less = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  };
  // For collinear points the lexicographic extremes are the ends of the segment they span.
  size_t lo = 0, hi = 0;
  for (size_t i = 1; i < p.size(); ++i) {
    if (less(p[i], p[lo])) lo = i;
    if (less(p[hi], p[i])) hi = i;
  }
  impl.line_origin = p[lo];
  impl.line_direction = (p[hi] - p[lo]).normalized();
  std::vector<std::pair<double, int>> along;
  along.reserve(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    along.emplace_back((p[i] - impl.line_origin).dot(impl.line_direction), int(i));
  }
  std::sort(along.begin(), along.end());
  for (const auto& a : along) {
    impl.line_t.push_back(a.first);
    impl.line_sites.push_back(a.second);
  }
}

void BuildGrid(GaitLibraryIndex::Impl& impl) {
  Eigen::Vector2d lo = impl.normalized[0], hi = impl.normalized[0];
  for (const Eigen::Vector2d& q : impl.normalized) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const int n = std::max(1, int(std::ceil(std::sqrt(double(impl.normalized.size())))));
  impl.grid_nx = n;
  impl.grid_ny = n;
  impl.grid_origin = lo;
  const Eigen::Vector2d extent = (hi - lo).cwiseMax(Eigen::Vector2d::Constant(1e-300));
  impl.grid_inv_cell = Eigen::Vector2d(double(n) / extent.x(), double(n) / extent.y());
  impl.grid_faces.assign(size_t(n) * size_t(n), 0);
  FaceHandle hint = impl.dt.finite_faces_begin();
  for (int iy = 0; iy < n; ++iy) {
    // Serpentine order: each cell starts from its neighbour's face, so the build is a short walk.
    for (int k = 0; k < n; ++k) {
      const int ix = (iy % 2 == 0) ? k : n - 1 - k;
      const Point centre(lo.x() + (ix + 0.5) / impl.grid_inv_cell.x(),
                         lo.y() + (iy + 0.5) / impl.grid_inv_cell.y());
      hint = impl.dt.locate(centre, hint);
      impl.grid_faces[size_t(iy) * size_t(n) + size_t(ix)] = hint->info();
    }
  }
}

}  // namespace

GaitLibraryIndex BuildGaitLibraryIndex(const RawGaitLibrary& raw, const GaitLibraryBuildOptions& options) {
  std::string why;
  if (!raw.Validate(&why)) throw Error("gait library: " + why);
  if (!(options.merge_distance >= 0.0) || !std::isfinite(options.merge_distance)) {
    throw Error("gait library: merge distance must be a finite number >= 0");
  }
  if (!(options.min_axis_scale > 0.0) || !std::isfinite(options.min_axis_scale)) {
    throw Error("gait library: minimum axis scale must be a finite number > 0");
  }

  GaitLibraryIndex index;
  index.dimension_ = raw.dimension;
  index.normalization_ = ComputeNormalization(raw, options.min_axis_scale);
  const SiteNormalization& norm = index.normalization_;
  const int n = int(raw.samples.size());
  const size_t dim = size_t(raw.dimension);

  std::vector<Eigen::Vector2d> normalized(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const RawGaitSample& s = raw.samples[size_t(i)];
    normalized[size_t(i)] = norm.Normalize(Eigen::Vector2d(s.step_length, s.step_height));
  }
  const std::vector<int> root = ClusterSites(normalized, options.merge_distance);

  // Sites in order of their first sample, so an unmerged library keeps the caller's order.
  std::vector<int> site_of_root(size_t(n), -1);
  std::vector<std::vector<int>> members;
  for (int i = 0; i < n; ++i) {
    int& site = site_of_root[size_t(root[size_t(i)])];
    if (site < 0) {
      site = int(members.size());
      members.emplace_back();
    }
    members[size_t(site)].push_back(i);
  }
  const int m = int(members.size());
  GaitLibraryIndex::Impl& impl = *index.impl_;
  index.site_ids_.resize(size_t(m));
  index.sites_.resize(size_t(m));
  index.values_.assign(size_t(m) * dim, 0.0);
  impl.normalized.resize(size_t(m));
  impl.is_merged.assign(size_t(m), 0);
  for (int site = 0; site < m; ++site) {
    const std::vector<int>& group = members[size_t(site)];
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    int id = raw.samples[size_t(group[0])].id;
    double* values = index.values_.data() + size_t(site) * dim;
    for (int i : group) {
      const RawGaitSample& s = raw.samples[size_t(i)];
      mean += Eigen::Vector2d(s.step_length, s.step_height);
      id = std::min(id, s.id);
      for (size_t k = 0; k < dim; ++k) values[k] += s.values[k];
    }
    const double inv = 1.0 / double(group.size());
    mean *= inv;
    for (size_t k = 0; k < dim; ++k) values[k] *= inv;
    index.site_ids_[size_t(site)] = id;
    index.sites_[size_t(site)] = mean;
    impl.normalized[size_t(site)] = norm.Normalize(mean);
    for (int i : group) index.id_to_site_.emplace_back(raw.samples[size_t(i)].id, site);
    if (group.size() > 1) {
      SiteMerge merge;
      merge.kept_id = id;
      merge.site = mean;
      for (int i : group) {
        merge.merged_ids.push_back(raw.samples[size_t(i)].id);
        merge.spread = std::max(merge.spread, (normalized[size_t(i)] - impl.normalized[size_t(site)]).norm());
      }
      std::sort(merge.merged_ids.begin(), merge.merged_ids.end());
      index.merges_.push_back(std::move(merge));
      impl.is_merged[size_t(site)] = 1;
    }
  }
  std::sort(index.id_to_site_.begin(), index.id_to_site_.end());
  std::sort(index.merges_.begin(), index.merges_.end(),
            [](const SiteMerge& a, const SiteMerge& b) { return a.kept_id < b.kept_id; });

  if (m == 1) {
    index.shape_ = LibraryShape::kSingleSite;
    impl.line_origin = impl.normalized[0];
    impl.line_t = {0.0};
    impl.line_sites = {0};
    return index;
  }
  if (m >= 3) {
    std::vector<std::pair<Point, int>> points;
    points.reserve(size_t(m));
    for (int i = 0; i < m; ++i) {
      points.emplace_back(Point(impl.normalized[size_t(i)].x(), impl.normalized[size_t(i)].y()), i);
    }
    impl.dt.insert(points.begin(), points.end());
    if (impl.dt.number_of_vertices() != size_t(m)) {
      // Cannot happen after merging exact duplicates; checked because a lost vertex would silently
      // drop a sample.
      throw Error("gait library: triangulation lost " + std::to_string(m - int(impl.dt.number_of_vertices())) +
                  " of " + std::to_string(m) + " sites");
    }
  }
  if (m >= 3 && impl.dt.dimension() == 2) {
    index.shape_ = LibraryShape::kTriangulated;
    for (auto f = impl.dt.all_faces_begin(); f != impl.dt.all_faces_end(); ++f) {
      f->info() = int(impl.faces.size());
      impl.faces.push_back(f);
    }
    BuildGrid(impl);
  } else {
    index.shape_ = (m == 2) ? LibraryShape::kTwoSites : LibraryShape::kCollinear;
    impl.dt.clear();
    BuildLine(impl);
  }
  return index;
}

}  // namespace walktune
