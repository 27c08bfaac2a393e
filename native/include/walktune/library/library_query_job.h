#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "walktune/library/gait_library_index.h"

namespace walktune {

enum class InterpolationMethod {
  kBarycentric,     // The paper's method: linear over the Delaunay triangle holding the query.
  kNaturalNeighbor  // Sibson's natural-neighbour coordinates (CGAL); smooth across triangle edges.
};

const char* InterpolationMethodName(InterpolationMethod method);

// Bits of LibraryQueryResult::flags. kOutsideHull may come with any of the shape bits.
enum QueryFlag : std::uint32_t {
  kQueryOutsideHull = 1u << 0,  // Answered at the nearest point of the hull, hull_distance > 0.
  kQuerySingleSite = 1u << 1,   // The library has one site.
  kQueryTwoSites = 1u << 2,     // The library has two sites (answered on their segment).
  kQueryCollinear = 1u << 3,    // The library's sites are collinear (answered on their line).
  kQueryOnVertex = 1u << 4,     // The answer is one site's values exactly.
  kQueryOnEdge = 1u << 5,       // The answer blends the two ends of one edge.
  kQueryMergedSite = 1u << 6,   // A contributing site is a merge of near-duplicate samples.
  // Natural neighbour was asked for but CGAL gave no coordinates, so the triangle's barycentric
  // weights were used instead (reported rather than hidden: it would mean a defect of the index).
  kQueryNaturalFellBack = 1u << 7,
};

// Remembers the face of the last query so that a sequence of queries along a path walks a few faces
// from there instead of starting over. One cursor per path (and per thread); it is only a hint, so a
// cursor used with another index is ignored, never wrong.
struct QueryCursor {
  const void* owner = nullptr;
  int face = -1;
  void Reset() { owner = nullptr; face = -1; }
};

// What a query produced besides the values. The vectors are cleared and refilled by every query, so
// reusing one result object along a path allocates nothing after the first query.
struct LibraryQueryResult {
  std::vector<int> site_indices;  // Contributing sites, by decreasing weight.
  std::vector<int> sample_ids;    // Their ids.
  std::vector<double> weights;    // Their weights, positive, summing to 1.
  std::uint32_t flags = 0;        // QueryFlag bits.
  // Distance from the query to the point it was answered at, leg lengths (0 inside the hull).
  double hull_distance = 0.0;
  // The point the values belong to, leg lengths: the query, or its nearest hull point.
  Eigen::Vector2d answered_at = Eigen::Vector2d::Zero();

  bool has(QueryFlag flag) const { return (flags & flag) != 0; }
};

// Interpolates the library's values at one (step length, step height) site.
// Inside the convex hull: barycentric over the located triangle (default) or natural neighbour.
// Outside: the nearest point of the hull (in normalised units), interpolated along that hull edge,
// with kOutsideHull and the distance. Degenerate libraries: see LibraryShape and docs/library.md.
struct LibraryQueryJob {
  // Job input.
  const GaitLibraryIndex* index = nullptr;
  double step_length = 0.0;  // Leg lengths.
  double step_height = 0.0;  // Leg lengths.
  InterpolationMethod method = InterpolationMethod::kBarycentric;
  QueryCursor* cursor = nullptr;  // Optional hint, updated by Run().
  // Job output.
  double* values = nullptr;  // index->dimension() values.
  int values_size = 0;
  LibraryQueryResult* result = nullptr;  // Optional.

  // Validates job parameters; on failure, the reason in *why when why is not null.
  bool Validate(std::string* why = nullptr) const;
  // Runs the job; throws walktune::Error with Validate()'s reason when invalid.
  void Run() const;
};

// Convenience for offline callers: one query, values returned in a new vector.
std::vector<double> QueryGaitLibrary(const GaitLibraryIndex& index, double step_length,
                                     double step_height,
                                     InterpolationMethod method = InterpolationMethod::kBarycentric,
                                     LibraryQueryResult* result = nullptr);

}  // namespace walktune
