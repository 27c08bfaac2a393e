#include "walktune/library/library_query_job.h"

#include <CGAL/natural_neighbor_coordinates_2.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "gait_library_index_impl.h"
#include "walktune/error.h"

namespace walktune {

namespace {

using library_internal::Delaunay;
using library_internal::FaceHandle;
using library_internal::Point;
using library_internal::VertexHandle;
using Contributions = std::vector<std::pair<int, double>>;  // (site index, weight).

// A query closer than this to its answer point (normalised units) counts as on the hull: it absorbs
// the rounding of projecting a point that lies on the segment or line already.
constexpr double kOnHullTolerance = 1e-12;

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

Eigen::Vector2d ToEigen(const Point& p) { return Eigen::Vector2d(p.x(), p.y()); }

// Appends the blend of sites a and b at parameter t in [0, 1] (0 = a); a zero weight is left out so
// that an end point gives exactly that site.
void AddSegmentBlend(int a, int b, double t, Contributions& out) {
  if (t <= 0.0) {
    out.emplace_back(a, 1.0);
  } else if (t >= 1.0) {
    out.emplace_back(b, 1.0);
  } else {
    out.emplace_back(a, 1.0 - t);
    out.emplace_back(b, t);
  }
}

double SegmentParameter(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& q) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  return len2 > 0.0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
}

// Two sites or collinear sites: the query is projected on their line and clamped to the extreme
// sites. Returns the answer point (normalised).
Eigen::Vector2d AnswerOnLine(const GaitLibraryIndex::Impl& impl, const Eigen::Vector2d& q,
                             Contributions& out) {
  const std::vector<double>& ts = impl.line_t;
  const double t = std::clamp((q - impl.line_origin).dot(impl.line_direction), ts.front(), ts.back());
  // j is the last site at or before t.
  size_t j = size_t(std::upper_bound(ts.begin(), ts.end(), t) - ts.begin());
  j = (j == 0) ? 0 : j - 1;
  if (j + 1 >= ts.size() || t == ts[j]) {
    out.emplace_back(impl.line_sites[j], 1.0);
    return impl.normalized[size_t(impl.line_sites[j])];
  }
  const double s = (t - ts[j]) / (ts[j + 1] - ts[j]);
  AddSegmentBlend(impl.line_sites[j], impl.line_sites[j + 1], s, out);
  return impl.line_origin + t * impl.line_direction;
}

// Outside the convex hull: the nearest hull point lies on an edge visible from the query, and the
// visible edges form one chain, so walk the chain both ways from the located infinite face.
Eigen::Vector2d AnswerOutsideHull(const GaitLibraryIndex::Impl& impl, const Point& p, FaceHandle located,
                                  Contributions& out) {
  const Delaunay& dt = impl.dt;
  const VertexHandle inf = dt.infinite_vertex();
  const Eigen::Vector2d q = ToEigen(p);
  auto edge_of = [&](FaceHandle g, VertexHandle& a, VertexHandle& b) {
    const int i = g->index(inf);
    a = g->vertex(dt.ccw(i));
    b = g->vertex(dt.cw(i));
  };
  auto visible = [&](FaceHandle g) {
    VertexHandle a, b;
    edge_of(g, a, b);
    return dt.orientation(a->point(), b->point(), p) == CGAL::LEFT_TURN;
  };
  double best_d2 = std::numeric_limits<double>::infinity();
  int best_a = -1, best_b = -1;
  double best_t = 0.0;
  Eigen::Vector2d best_point = q;
  auto consider = [&](FaceHandle g) {
    VertexHandle a, b;
    edge_of(g, a, b);
    const Eigen::Vector2d pa = ToEigen(a->point()), pb = ToEigen(b->point());
    const double t = SegmentParameter(pa, pb, q);
    const Eigen::Vector2d c = pa + t * (pb - pa);
    const double d2 = (q - c).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_a = a->info();
      best_b = b->info();
      best_t = t;
      best_point = c;
    }
  };
  const size_t hull_size = dt.number_of_faces() == 0 ? 0 : impl.faces.size() - dt.number_of_faces();
  if (dt.is_infinite(located) && visible(located)) {
    consider(located);
    for (int side = 0; side < 2; ++side) {
      FaceHandle g = located;
      for (size_t steps = 0; steps < hull_size; ++steps) {
        const int i = g->index(inf);
        g = g->neighbor(side == 0 ? dt.ccw(i) : dt.cw(i));
        if (g == located || !visible(g)) break;
        consider(g);
      }
    }
  } else {
    // Not expected from locate(); checking every hull edge keeps the answer right regardless.
    auto start = dt.incident_faces(inf), g = start;
    do {
      consider(g);
    } while (++g != start);
  }
  if (best_t <= 0.0) best_point = impl.normalized[size_t(best_a)];
  if (best_t >= 1.0) best_point = impl.normalized[size_t(best_b)];
  AddSegmentBlend(best_a, best_b, best_t, out);
  return best_point;
}

struct VertexToSite {
  std::pair<int, double> operator()(const std::pair<VertexHandle, double>& vertex_weight) const {
    return {vertex_weight.first->info(), vertex_weight.second};
  }
};

void Barycentric(FaceHandle f, const Eigen::Vector2d& q, Contributions& out) {
  const Eigen::Vector2d a = ToEigen(f->vertex(0)->point());
  const Eigen::Vector2d b = ToEigen(f->vertex(1)->point());
  const Eigen::Vector2d c = ToEigen(f->vertex(2)->point());
  // The exact predicates put q inside or on this face; rounding can still make a weight a hair below
  // zero next to an edge, so weights are clamped and renormalised.
  double w[3] = {std::max(0.0, Cross(b - q, c - q)), std::max(0.0, Cross(c - q, a - q)),
                 std::max(0.0, Cross(a - q, b - q))};
  const double sum = w[0] + w[1] + w[2];
  for (int k = 0; k < 3; ++k) {
    if (w[k] > 0.0) out.emplace_back(f->vertex(k)->info(), w[k] / sum);
  }
}

// Returns the answer point (normalised), fills the contributions and may add kQueryNaturalFellBack.
Eigen::Vector2d AnswerTriangulated(const GaitLibraryIndex& index, const Eigen::Vector2d& q,
                                   InterpolationMethod method, QueryCursor* cursor, Contributions& out,
                                   std::uint32_t& flags) {
  const GaitLibraryIndex::Impl& impl = index.impl();
  const Delaunay& dt = impl.dt;
  FaceHandle hint;
  if (cursor && cursor->owner == &index && cursor->face >= 0 && size_t(cursor->face) < impl.faces.size()) {
    hint = impl.faces[size_t(cursor->face)];
  } else {
    const int ix = std::clamp(int(std::floor((q.x() - impl.grid_origin.x()) * impl.grid_inv_cell.x())), 0,
                              impl.grid_nx - 1);
    const int iy = std::clamp(int(std::floor((q.y() - impl.grid_origin.y()) * impl.grid_inv_cell.y())), 0,
                              impl.grid_ny - 1);
    hint = impl.faces[size_t(impl.grid_faces[size_t(iy) * size_t(impl.grid_nx) + size_t(ix)])];
  }
  const Point p(q.x(), q.y());
  Delaunay::Locate_type lt;
  int li = 0;
  const FaceHandle f = dt.locate(p, lt, li, hint);
  if (cursor) {
    cursor->owner = &index;
    cursor->face = f->info();
  }
  switch (lt) {
    case Delaunay::VERTEX:
      out.emplace_back(f->vertex(li)->info(), 1.0);
      return impl.normalized[size_t(f->vertex(li)->info())];
    case Delaunay::EDGE:
      if (method == InterpolationMethod::kBarycentric || dt.is_infinite(f) || dt.is_infinite(f->neighbor(li))) {
        // On an edge both triangles agree, and natural neighbour reduces to this on a hull edge.
        const VertexHandle a = f->vertex(dt.ccw(li)), b = f->vertex(dt.cw(li));
        AddSegmentBlend(a->info(), b->info(), SegmentParameter(ToEigen(a->point()), ToEigen(b->point()), q),
                        out);
        return q;
      }
      break;
    case Delaunay::FACE:
      if (method == InterpolationMethod::kBarycentric) {
        Barycentric(f, q, out);
        return q;
      }
      break;
    case Delaunay::OUTSIDE_CONVEX_HULL:
    case Delaunay::OUTSIDE_AFFINE_HULL:
      return AnswerOutsideHull(impl, p, f, out);
  }
  // The conflict zone goes into a reused vector and CGAL is given it, instead of letting CGAL locate
  // again and collect the zone in a fresh std::list on every query.
  thread_local std::vector<Delaunay::Edge> hole;
  hole.clear();
  dt.get_boundary_of_conflicts(p, std::back_inserter(hole), f);
  const auto coordinates = CGAL::natural_neighbor_coordinates_2(dt, p, std::back_inserter(out), VertexToSite(),
                                                                hole.begin(), hole.end());
  if (!coordinates.third || !(coordinates.second > 0.0)) {
    // CGAL declines only outside the hull, which was handled above; should it decline here, the
    // triangle answers and the caller is told.
    out.clear();
    flags |= kQueryNaturalFellBack;
    Barycentric(f, q, out);
    return q;
  }
  const double inv = 1.0 / coordinates.second;
  for (auto& c : out) c.second *= inv;
  return q;
}

}  // namespace

const char* InterpolationMethodName(InterpolationMethod method) {
  switch (method) {
    case InterpolationMethod::kBarycentric: return "barycentric";
    case InterpolationMethod::kNaturalNeighbor: return "natural";
  }
  return "unknown";
}

bool LibraryQueryJob::Validate(std::string* why) const {
  auto fail = [&](const char* message) {
    if (why) *why = message;
    return false;
  };
  if (!index) return fail("library query: no library index given");
  if (!std::isfinite(step_length)) return fail("library query: step length is not a finite number");
  if (!std::isfinite(step_height)) return fail("library query: step height is not a finite number");
  if (method != InterpolationMethod::kBarycentric && method != InterpolationMethod::kNaturalNeighbor) {
    return fail("library query: unknown interpolation method");
  }
  if (index->dimension() > 0 && !values) return fail("library query: no output values buffer given");
  if (values_size != index->dimension()) {
    if (why) {
      *why = "library query: output buffer holds " + std::to_string(values_size) +
             " values, the library's dimension is " + std::to_string(index->dimension());
    }
    return false;
  }
  return true;
}

void LibraryQueryJob::Run() const {
  std::string why;
  if (!Validate(&why)) throw Error(why);
  const GaitLibraryIndex::Impl& impl = index->impl();
  const SiteNormalization& norm = index->normalization();
  const Eigen::Vector2d query(step_length, step_height);
  const Eigen::Vector2d q = norm.Normalize(query);

  // Scratch kept per thread so that a query allocates nothing once it has grown.
  thread_local Contributions contributions;
  contributions.clear();
  std::uint32_t flags = 0;
  Eigen::Vector2d at = Eigen::Vector2d::Zero();
  switch (index->shape()) {
    case LibraryShape::kSingleSite:
      contributions.emplace_back(0, 1.0);
      at = impl.normalized[0];
      flags |= kQuerySingleSite;
      break;
    case LibraryShape::kTwoSites:
    case LibraryShape::kCollinear:
      at = AnswerOnLine(impl, q, contributions);
      flags |= index->shape() == LibraryShape::kTwoSites ? kQueryTwoSites : kQueryCollinear;
      break;
    case LibraryShape::kTriangulated:
      at = AnswerTriangulated(*index, q, method, cursor, contributions, flags);
      break;
  }

  // Largest weight first, so that the CLI and the result read naturally. Insertion sort: a handful of
  // entries, stable, and unlike std::stable_sort it never allocates.
  for (size_t i = 1; i < contributions.size(); ++i) {
    const std::pair<int, double> c = contributions[i];
    size_t j = i;
    for (; j > 0 && contributions[j - 1].second < c.second; --j) contributions[j] = contributions[j - 1];
    contributions[j] = c;
  }

  const int dim = index->dimension();
  std::fill(values, values + dim, 0.0);
  bool merged = false;
  for (const auto& c : contributions) {
    const double* v = index->site_values(c.first);
    const double w = c.second;
    for (int k = 0; k < dim; ++k) values[k] += w * v[k];
    merged = merged || impl.is_merged[size_t(c.first)] != 0;
  }
  if (contributions.size() == 1) flags |= kQueryOnVertex;
  if (contributions.size() == 2) flags |= kQueryOnEdge;
  if (merged) flags |= kQueryMergedSite;

  const bool outside = (q - at).norm() > kOnHullTolerance;
  if (outside) flags |= kQueryOutsideHull;
  if (result) {
    result->site_indices.clear();
    result->sample_ids.clear();
    result->weights.clear();
    for (const auto& c : contributions) {
      result->site_indices.push_back(c.first);
      result->sample_ids.push_back(index->site_ids()[size_t(c.first)]);
      result->weights.push_back(c.second);
    }
    result->flags = flags;
    result->answered_at = outside ? norm.Denormalize(at) : query;
    result->hull_distance = outside ? (result->answered_at - query).norm() : 0.0;
  }
}

std::vector<double> QueryGaitLibrary(const GaitLibraryIndex& index, double step_length, double step_height,
                                     InterpolationMethod method, LibraryQueryResult* result) {
  std::vector<double> values(size_t(index.dimension()));
  LibraryQueryJob job;
  job.index = &index;
  job.step_length = step_length;
  job.step_height = step_height;
  job.method = method;
  job.values = values.data();
  job.values_size = int(values.size());
  job.result = result;
  job.Run();
  return values;
}

}  // namespace walktune
