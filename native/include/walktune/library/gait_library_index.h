#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

#include "walktune/library/raw_gait_library.h"

namespace walktune {

// How the sites are scaled before triangulating: normalised = (site - center) / scale, per axis.
// center is the mean and scale the population standard deviation of the input samples on that axis
// (floored at BuildOptions::min_axis_scale), so that step length and step height weigh alike in the
// Delaunay criterion, in "nearest point on the hull" and in the merge distance.
struct SiteNormalization {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d scale = Eigen::Vector2d::Ones();

  Eigen::Vector2d Normalize(const Eigen::Vector2d& site) const {
    return (site - center).cwiseQuotient(scale);
  }
  Eigen::Vector2d Denormalize(const Eigen::Vector2d& normalized) const {
    return normalized.cwiseProduct(scale) + center;
  }
};

// A group of input samples whose sites were closer than the merge distance and became one site with
// the mean site and mean values. The site keeps the smallest id of the group.
struct SiteMerge {
  int kept_id = 0;
  std::vector<int> merged_ids;  // Every id of the group, kept_id included, ascending.
  Eigen::Vector2d site = Eigen::Vector2d::Zero();  // Mean site, leg lengths.
  double spread = 0.0;  // Largest distance of a member from the mean, normalised units.
};

// What the sites span once merged; decides how queries are answered.
enum class LibraryShape {
  kSingleSite,    // One site: every query answers that site.
  kTwoSites,      // Two sites: projection onto the segment, clamped to its ends.
  kCollinear,     // Three or more sites on one line: projection onto the line, clamped to the ends.
  kTriangulated,  // A proper Delaunay triangulation.
};

const char* LibraryShapeName(LibraryShape shape);

// Options of BuildGaitLibraryIndex.
struct GaitLibraryBuildOptions {
  // Sites closer than this in normalised units (standard deviations) are merged. Near-duplicate sites
  // would make sliver triangles across which the values jump.
  double merge_distance = 1e-3;
  // Floor of the per-axis scale, leg lengths (1e-3 is about a millimetre). Without it an axis whose
  // samples are almost constant would have its rounding noise blown up to a unit spread.
  double min_axis_scale = 1e-3;
};

// Built, immutable gait library: merged sites, their values laid out flat, and a Delaunay
// triangulation of the normalised sites with a grid of start faces for locating. Queries go through
// LibraryQueryJob. Movable, not copyable (the triangulation's handles are tied to its storage).
class GaitLibraryIndex {
 public:
  struct Impl;

  GaitLibraryIndex();
  GaitLibraryIndex(GaitLibraryIndex&&) noexcept;
  GaitLibraryIndex& operator=(GaitLibraryIndex&&) noexcept;
  GaitLibraryIndex(const GaitLibraryIndex&) = delete;
  GaitLibraryIndex& operator=(const GaitLibraryIndex&) = delete;
  ~GaitLibraryIndex();

  int dimension() const { return dimension_; }
  int site_count() const { return int(site_ids_.size()); }
  LibraryShape shape() const { return shape_; }
  const SiteNormalization& normalization() const { return normalization_; }
  const std::vector<SiteMerge>& merges() const { return merges_; }

  // Per site (after merging): its id and its position in leg lengths.
  const std::vector<int>& site_ids() const { return site_ids_; }
  const std::vector<Eigen::Vector2d>& sites() const { return sites_; }
  // The dimension values of site i.
  const double* site_values(int i) const { return values_.data() + size_t(i) * dimension_; }
  // Site index of an id (merged ids map to their site); -1 when unknown.
  int FindSite(int id) const;

  // Edges of the triangulation as pairs of site indices (lower index first), sorted. For collinear
  // and two-site libraries, the segments between consecutive sites along the line.
  std::vector<std::array<int, 2>> Edges() const;
  // Triangles as site indices, counter-clockwise in (step length, step height); empty unless
  // triangulated.
  std::vector<std::array<int, 3>> Triangles() const;
  // Convex hull as site indices, counter-clockwise; for degenerate shapes the extreme sites.
  std::vector<int> Hull() const;

  const Impl& impl() const { return *impl_; }

 private:
  friend GaitLibraryIndex BuildGaitLibraryIndex(const RawGaitLibrary&, const GaitLibraryBuildOptions&);

  int dimension_ = 0;
  LibraryShape shape_ = LibraryShape::kSingleSite;
  SiteNormalization normalization_;
  std::vector<SiteMerge> merges_;
  std::vector<int> site_ids_;
  std::vector<Eigen::Vector2d> sites_;
  std::vector<double> values_;          // [site * dimension + k].
  std::vector<std::pair<int, int>> id_to_site_;  // Sorted by id, for FindSite.
  std::unique_ptr<Impl> impl_;
};

// Builds the runtime index: validates the raw library (throws walktune::Error naming the sample),
// normalises the sites, merges near-duplicates, triangulates.
GaitLibraryIndex BuildGaitLibraryIndex(const RawGaitLibrary& raw,
                                       const GaitLibraryBuildOptions& options = {});

}  // namespace walktune
