#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "walktune/error.h"
#include "walktune/library/gait_library_index.h"
#include "walktune/library/library_query_job.h"

namespace walktune {
namespace {

struct Site {
  int id;
  double x, y;
};

// Values of a site: a few affine functions of the site plus a value that is the id, so a test can
// tell exactly which samples were blended.
std::vector<double> AffineValues(double x, double y, int id) {
  return {1.0 + 2.0 * x - 3.0 * y, -0.5 + 0.25 * x + 4.0 * y, 7.0 * x, double(id)};
}

RawGaitLibrary MakeLibrary(const std::vector<Site>& sites) {
  RawGaitLibrary raw;
  raw.dimension = 4;
  for (const Site& s : sites) raw.samples.push_back({s.id, s.x, s.y, AffineValues(s.x, s.y, s.id)});
  return raw;
}

double WeightSum(const LibraryQueryResult& r) {
  double sum = 0.0;
  for (double w : r.weights) sum += w;
  return sum;
}

const InterpolationMethod kMethods[] = {InterpolationMethod::kBarycentric,
                                        InterpolationMethod::kNaturalNeighbor};

TEST(GaitLibraryIndex, QueryAtVertexReturnsThatSampleExactly) {
  const std::vector<Site> sites = {{0, 0.55, 0.06}, {1, 0.80, 0.09}, {2, 0.62, 0.14},
                                   {3, 0.71, 0.05}, {4, 0.95, 0.12}, {5, 0.67, 0.10}};
  const GaitLibraryIndex index = BuildGaitLibraryIndex(MakeLibrary(sites));
  ASSERT_EQ(index.shape(), LibraryShape::kTriangulated);
  for (InterpolationMethod method : kMethods) {
    for (const Site& s : sites) {
      LibraryQueryResult r;
      const std::vector<double> v = QueryGaitLibrary(index, s.x, s.y, method, &r);
      const std::vector<double> expected = AffineValues(s.x, s.y, s.id);
      for (size_t k = 0; k < v.size(); ++k) EXPECT_EQ(v[k], expected[k]) << InterpolationMethodName(method);
      ASSERT_EQ(r.sample_ids.size(), 1u);
      EXPECT_EQ(r.sample_ids[0], s.id);
      EXPECT_EQ(r.weights[0], 1.0);
      EXPECT_TRUE(r.has(kQueryOnVertex));
      EXPECT_FALSE(r.has(kQueryOutsideHull));
      EXPECT_EQ(r.hull_distance, 0.0);
    }
  }
}

TEST(GaitLibraryIndex, QueryOnEdgeBlendsItsTwoVertices) {
  // One triangle; its edges are hull edges. And a square split by the diagonal for an interior edge.
  const GaitLibraryIndex triangle = BuildGaitLibraryIndex(MakeLibrary({{0, 0.0, 0.0}, {1, 1.0, 0.0}, {2, 0.4, 1.0}}));
  for (InterpolationMethod method : kMethods) {
    LibraryQueryResult r;
    // A quarter of the way from sample 0 to sample 1.
    const std::vector<double> v = QueryGaitLibrary(triangle, 0.25, 0.0, method, &r);
    ASSERT_EQ(r.sample_ids.size(), 2u);
    EXPECT_EQ(r.sample_ids[0], 0);
    EXPECT_EQ(r.sample_ids[1], 1);
    EXPECT_NEAR(r.weights[0], 0.75, 1e-12);
    EXPECT_NEAR(r.weights[1], 0.25, 1e-12);
    EXPECT_NEAR(v[3], 0.25, 1e-12);  // The id value blends as 0.75 * 0 + 0.25 * 1.
    EXPECT_TRUE(r.has(kQueryOnEdge));
    EXPECT_FALSE(r.has(kQueryOutsideHull));
  }
  // Kite whose short diagonal (1-3) is the Delaunay edge: a point on it blends only 1 and 3.
  const GaitLibraryIndex kite = BuildGaitLibraryIndex(
      MakeLibrary({{0, 0.0, 0.0}, {1, 1.0, -0.3}, {2, 2.0, 0.0}, {3, 1.0, 0.3}}));
  LibraryQueryResult r;
  const std::vector<double> v = QueryGaitLibrary(kite, 1.0, 0.15, InterpolationMethod::kBarycentric, &r);
  ASSERT_EQ(r.sample_ids.size(), 2u);
  EXPECT_EQ(r.sample_ids[0] + r.sample_ids[1], 4);
  EXPECT_NEAR(r.weights[0], 0.75, 1e-12);
  EXPECT_NEAR(v[3], 0.75 * 3 + 0.25 * 1, 1e-12);
}

TEST(GaitLibraryIndex, QueryAtCentroidGivesTheMean) {
  const std::vector<Site> sites = {{10, 0.5, 0.05}, {11, 0.9, 0.07}, {12, 0.6, 0.15}};
  const GaitLibraryIndex index = BuildGaitLibraryIndex(MakeLibrary(sites));
  const double cx = (0.5 + 0.9 + 0.6) / 3.0, cy = (0.05 + 0.07 + 0.15) / 3.0;
  for (InterpolationMethod method : kMethods) {
    LibraryQueryResult r;
    const std::vector<double> v = QueryGaitLibrary(index, cx, cy, method, &r);
    ASSERT_EQ(r.weights.size(), 3u);
    for (double w : r.weights) EXPECT_NEAR(w, 1.0 / 3.0, 1e-12);
    std::vector<double> mean(4, 0.0);
    for (const Site& s : sites) {
      const std::vector<double> sv = AffineValues(s.x, s.y, s.id);
      for (size_t k = 0; k < 4; ++k) mean[k] += sv[k] / 3.0;
    }
    for (size_t k = 0; k < 4; ++k) EXPECT_NEAR(v[k], mean[k], 1e-12);
    EXPECT_EQ(r.flags & (kQueryOutsideHull | kQueryOnEdge | kQueryOnVertex), 0u);
  }
}

TEST(GaitLibraryIndex, OutsideTheHullAnswersAtTheNearestHullPoint) {
  // Symmetric triangle: both axes have the same spread, so nearest in normalised units is nearest in
  // leg lengths too and the expectations can be computed by hand.
  const GaitLibraryIndex index = BuildGaitLibraryIndex(MakeLibrary({{0, 0.0, 0.0}, {1, 1.0, 0.0}, {2, 0.0, 1.0}}));
  EXPECT_DOUBLE_EQ(index.normalization().scale.x(), index.normalization().scale.y());
  for (InterpolationMethod method : kMethods) {
    LibraryQueryResult r;
    std::vector<double> v = QueryGaitLibrary(index, 0.5, -1.0, method, &r);
    EXPECT_TRUE(r.has(kQueryOutsideHull));
    EXPECT_NEAR(r.hull_distance, 1.0, 1e-12);
    EXPECT_NEAR(r.answered_at.x(), 0.5, 1e-12);
    EXPECT_NEAR(r.answered_at.y(), 0.0, 1e-12);
    EXPECT_NEAR(v[3], 0.5, 1e-12);  // Half of sample 0, half of sample 1.

    v = QueryGaitLibrary(index, 2.0, 2.0, method, &r);  // Nearest: middle of the long edge.
    EXPECT_TRUE(r.has(kQueryOutsideHull));
    EXPECT_NEAR(r.hull_distance, std::sqrt(4.5), 1e-12);
    EXPECT_NEAR(r.answered_at.x(), 0.5, 1e-12);
    EXPECT_NEAR(v[3], 1.5, 1e-12);

    v = QueryGaitLibrary(index, -1.0, -2.0, method, &r);  // Nearest: the corner sample 0, exactly.
    EXPECT_TRUE(r.has(kQueryOutsideHull));
    EXPECT_TRUE(r.has(kQueryOnVertex));
    EXPECT_NEAR(r.hull_distance, std::sqrt(5.0), 1e-12);
    const std::vector<double> corner = AffineValues(0.0, 0.0, 0);
    for (size_t k = 0; k < 4; ++k) EXPECT_EQ(v[k], corner[k]);
  }
}

TEST(GaitLibraryIndex, OutsideAnswerMatchesBruteForceOverHullEdges) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(0.4, 1.0), uy(0.02, 0.16), far(-1.0, 2.5);
  std::vector<Site> sites;
  for (int i = 0; i < 200; ++i) sites.push_back({i, ux(rng), uy(rng)});
  const GaitLibraryIndex index = BuildGaitLibraryIndex(MakeLibrary(sites));
  const std::vector<int> hull = index.Hull();
  const SiteNormalization& norm = index.normalization();
  int outside = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Vector2d query(far(rng), far(rng) * 0.2);
    LibraryQueryResult r;
    QueryGaitLibrary(index, query.x(), query.y(), InterpolationMethod::kBarycentric, &r);
    if (!r.has(kQueryOutsideHull)) continue;
    ++outside;
    const Eigen::Vector2d q = norm.Normalize(query);
    double best = 1e300;
    for (size_t i = 0; i < hull.size(); ++i) {
      const Eigen::Vector2d a = norm.Normalize(index.sites()[size_t(hull[i])]);
      const Eigen::Vector2d b = norm.Normalize(index.sites()[size_t(hull[(i + 1) % hull.size()])]);
      const double t = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      best = std::min(best, (q - (a + t * (b - a))).norm());
    }
    EXPECT_NEAR((norm.Normalize(r.answered_at) - q).norm(), best, 1e-9);
    EXPECT_NEAR(r.hull_distance, (r.answered_at - query).norm(), 1e-12);
    EXPECT_NEAR(WeightSum(r), 1.0, 1e-12);
  }
  EXPECT_GT(outside, 1000);
}

TEST(GaitLibraryIndex, SingleSampleAnswersThatSample) {
  const GaitLibraryIndex index = BuildGaitLibraryIndex(MakeLibrary({{4, 0.7, 0.1}}));
  EXPECT_EQ(index.shape(), LibraryShape::kSingleSite);
  LibraryQueryResult r;
  const std::vector<double> v = QueryGaitLibrary(index, 1.0, 0.5, InterpolationMethod::kNaturalNeighbor, &r);
  EXPECT_EQ(v, AffineValues(0.7, 0.1, 4));
  EXPECT_TRUE(r.has(kQuerySingleSite));
  EXPECT_TRUE(r.has(kQueryOutsideHull));
  EXPECT_NEAR(r.hull_distance, 0.5, 1e-12);
  QueryGaitLibrary(index, 0.7, 0.1, InterpolationMethod::kBarycentric, &r);
  EXPECT_FALSE(r.has(kQueryOutsideHull));
  EXPECT_EQ(r.hull_distance, 0.0);
}

TEST(GaitLibraryIndex, TwoSamplesProjectOntoTheirSegmentClamped) {
  const GaitLibraryIndex index = BuildGaitLibraryIndex(MakeLibrary({{1, 0.5, 0.1}, {2, 0.9, 0.1}}));
  EXPECT_EQ(index.shape(), LibraryShape::kTwoSites);
  LibraryQueryResult r;
  std::vector<double> v = QueryGaitLibrary(index, 0.6, 0.1, InterpolationMethod::kBarycentric, &r);
  EXPECT_TRUE(r.has(kQueryTwoSites));
  EXPECT_FALSE(r.has(kQueryOutsideHull));
  EXPECT_NEAR(v[3], 0.75 * 1 + 0.25 * 2, 1e-12);
  // Off the segment's line: projected (the y axis is floored, its scale is min_axis_scale).
  v = QueryGaitLibrary(index, 0.8, 0.13, InterpolationMethod::kBarycentric, &r);
  EXPECT_TRUE(r.has(kQueryOutsideHull));
  EXPECT_NEAR(r.answered_at.x(), 0.8, 1e-12);
  EXPECT_NEAR(r.answered_at.y(), 0.1, 1e-12);
  EXPECT_NEAR(r.hull_distance, 0.03, 1e-12);
  EXPECT_NEAR(v[3], 0.25 * 1 + 0.75 * 2, 1e-12);
  // Beyond an end: clamped to that sample exactly.
  v = QueryGaitLibrary(index, 2.0, 0.1, InterpolationMethod::kNaturalNeighbor, &r);
  EXPECT_TRUE(r.has(kQueryOutsideHull));
  EXPECT_TRUE(r.has(kQueryOnVertex));
  EXPECT_EQ(v, AffineValues(0.9, 0.1, 2));
  EXPECT_NEAR(r.hull_distance, 1.1, 1e-12);
}

TEST(GaitLibraryIndex, CollinearSamplesProjectOntoTheirLineClamped) {
  const GaitLibraryIndex index =
      BuildGaitLibraryIndex(MakeLibrary({{0, 0.2, 0.2}, {3, 0.8, 0.8}, {1, 0.4, 0.4}, {2, 0.6, 0.6}}));
  EXPECT_EQ(index.shape(), LibraryShape::kCollinear);
  EXPECT_EQ(index.Edges().size(), 3u);
  LibraryQueryResult r;
  std::vector<double> v = QueryGaitLibrary(index, 0.5, 0.5, InterpolationMethod::kBarycentric, &r);
  EXPECT_TRUE(r.has(kQueryCollinear));
  EXPECT_FALSE(r.has(kQueryOutsideHull));
  EXPECT_NEAR(v[3], 1.5, 1e-12);
  // (0.4, 0.6) projects to (0.5, 0.5), between samples 1 and 2.
  v = QueryGaitLibrary(index, 0.4, 0.6, InterpolationMethod::kBarycentric, &r);
  EXPECT_TRUE(r.has(kQueryOutsideHull));
  EXPECT_NEAR(r.answered_at.x(), 0.5, 1e-12);
  EXPECT_NEAR(r.hull_distance, std::sqrt(0.02), 1e-12);
  EXPECT_NEAR(v[3], 1.5, 1e-12);
  const std::vector<double> affine = AffineValues(0.5, 0.5, 0);
  for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(v[k], affine[k], 1e-12);
  v = QueryGaitLibrary(index, 5.0, 5.0, InterpolationMethod::kBarycentric, &r);
  EXPECT_EQ(v, AffineValues(0.8, 0.8, 3));
  EXPECT_TRUE(r.has(kQueryOnVertex));
}

TEST(GaitLibraryIndex, DuplicateAndNearDuplicateSitesAreMergedAndRecorded) {
  RawGaitLibrary raw = MakeLibrary({{5, 0.5, 0.1}, {3, 0.5, 0.1}, {8, 0.9, 0.1}, {9, 0.7, 0.15},
                                    {4, 0.9 + 1e-7, 0.1}});
  const GaitLibraryIndex index = BuildGaitLibraryIndex(raw);
  EXPECT_EQ(index.site_count(), 3);
  ASSERT_EQ(index.merges().size(), 2u);
  EXPECT_EQ(index.merges()[0].kept_id, 3);
  EXPECT_EQ(index.merges()[0].merged_ids, (std::vector<int>{3, 5}));
  EXPECT_EQ(index.merges()[1].kept_id, 4);
  EXPECT_EQ(index.merges()[1].merged_ids, (std::vector<int>{4, 8}));
  EXPECT_EQ(index.FindSite(5), index.FindSite(3));
  EXPECT_EQ(index.FindSite(8), index.FindSite(4));
  EXPECT_EQ(index.FindSite(99), -1);
  LibraryQueryResult r;
  const std::vector<double> v = QueryGaitLibrary(index, 0.5, 0.1, InterpolationMethod::kBarycentric, &r);
  ASSERT_EQ(r.sample_ids.size(), 1u);
  EXPECT_EQ(r.sample_ids[0], 3);
  EXPECT_TRUE(r.has(kQueryMergedSite));
  EXPECT_NEAR(v[3], 4.0, 1e-12);  // Mean of ids 5 and 3.
  // With no merge distance only exact duplicates merge.
  GaitLibraryBuildOptions exact;
  exact.merge_distance = 0.0;
  EXPECT_EQ(BuildGaitLibraryIndex(raw, exact).site_count(), 4);
}

TEST(GaitLibraryIndex, WeightsSumToOneAndReproduceLinearFunctions) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0.4, 1.0), uy(0.02, 0.16), u01(0.0, 1.0);
  std::vector<Site> sites;
  for (int i = 0; i < 60; ++i) sites.push_back({i, ux(rng), uy(rng)});
  const GaitLibraryIndex index = BuildGaitLibraryIndex(MakeLibrary(sites));
  const std::vector<std::array<int, 3>> triangles = index.Triangles();
  for (InterpolationMethod method : kMethods) {
    for (int trial = 0; trial < 500; ++trial) {
      // A random point of a random triangle is inside the hull by construction.
      const std::array<int, 3>& t = triangles[size_t(trial) % triangles.size()];
      double a = u01(rng), b = u01(rng);
      if (a + b > 1.0) a = 1.0 - a, b = 1.0 - b;
      const Eigen::Vector2d p = index.sites()[size_t(t[0])] +
                                a * (index.sites()[size_t(t[1])] - index.sites()[size_t(t[0])]) +
                                b * (index.sites()[size_t(t[2])] - index.sites()[size_t(t[0])]);
      LibraryQueryResult r;
      const std::vector<double> v = QueryGaitLibrary(index, p.x(), p.y(), method, &r);
      EXPECT_FALSE(r.has(kQueryOutsideHull));
      EXPECT_NEAR(WeightSum(r), 1.0, 1e-12);
      for (double w : r.weights) EXPECT_GT(w, 0.0);
      if (method == InterpolationMethod::kBarycentric) EXPECT_LE(r.weights.size(), 3u);
      const std::vector<double> expected = AffineValues(p.x(), p.y(), 0);
      for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(v[k], expected[k], 1e-10) << InterpolationMethodName(method);
    }
  }
}

TEST(GaitLibraryIndex, NaturalNeighbourDiffersFromBarycentricInside) {
  // Same library, same query: both reproduce the affine values but blend the id value differently,
  // which shows natural neighbour really uses more than the triangle.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0.4, 1.0), uy(0.02, 0.16);
  std::vector<Site> sites;
  for (int i = 0; i < 30; ++i) sites.push_back({i, ux(rng), uy(rng)});
  const GaitLibraryIndex index = BuildGaitLibraryIndex(MakeLibrary(sites));
  int more_than_three = 0;
  for (const auto& t : index.Triangles()) {
    const Eigen::Vector2d c = (index.sites()[size_t(t[0])] + index.sites()[size_t(t[1])] + index.sites()[size_t(t[2])]) / 3.0;
    LibraryQueryResult r;
    QueryGaitLibrary(index, c.x(), c.y(), InterpolationMethod::kNaturalNeighbor, &r);
    if (r.weights.size() > 3) ++more_than_three;
    // Inside the hull CGAL always answers; a fallback to the triangle would be reported by this flag.
    EXPECT_FALSE(r.has(kQueryNaturalFellBack));
  }
  EXPECT_GT(more_than_three, 0);
}

TEST(GaitLibraryIndex, CursorAlongAPathGivesTheSameAnswers) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(0.4, 1.0), uy(0.02, 0.16);
  std::vector<Site> sites;
  for (int i = 0; i < 300; ++i) sites.push_back({i, ux(rng), uy(rng)});
  const GaitLibraryIndex index = BuildGaitLibraryIndex(MakeLibrary(sites));
  for (InterpolationMethod method : kMethods) {
    QueryCursor cursor;
    std::vector<double> with(4), without(4);
    LibraryQueryResult rw, ro;
    for (int i = 0; i <= 400; ++i) {
      // A path that leaves the hull on both sides.
      const double s = i / 400.0;
      LibraryQueryJob job;
      job.index = &index;
      job.step_length = 0.3 + 0.8 * s;
      job.step_height = 0.09 + 0.06 * std::sin(12.0 * s);
      job.method = method;
      job.values = with.data();
      job.values_size = 4;
      job.result = &rw;
      job.cursor = &cursor;
      job.Run();
      job.cursor = nullptr;
      job.values = without.data();
      job.result = &ro;
      job.Run();
      EXPECT_EQ(rw.sample_ids, ro.sample_ids);
      for (size_t k = 0; k < 4; ++k) EXPECT_NEAR(with[k], without[k], 1e-12);
      EXPECT_EQ(rw.flags, ro.flags);
    }
    EXPECT_EQ(cursor.owner, &index);
  }
}

TEST(GaitLibraryIndex, TriangulationExportIsConsistent) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> ux(0.4, 1.0), uy(0.02, 0.16);
  std::vector<Site> sites;
  for (int i = 0; i < 100; ++i) sites.push_back({i, ux(rng), uy(rng)});
  const GaitLibraryIndex index = BuildGaitLibraryIndex(MakeLibrary(sites));
  const size_t n = size_t(index.site_count()), h = index.Hull().size();
  // Euler's formula for a triangulated point set with h hull vertices.
  EXPECT_EQ(index.Edges().size(), 3 * n - 3 - h);
  EXPECT_EQ(index.Triangles().size(), 2 * n - 2 - h);
  const std::vector<int> hull = index.Hull();
  double area2 = 0.0;
  for (size_t i = 0; i < h; ++i) {
    const Eigen::Vector2d& a = index.sites()[size_t(hull[i])];
    const Eigen::Vector2d& b = index.sites()[size_t(hull[(i + 1) % h])];
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  EXPECT_GT(area2, 0.0);
}

TEST(GaitLibraryIndex, MovedIndexStillAnswers) {
  GaitLibraryIndex a = BuildGaitLibraryIndex(MakeLibrary({{0, 0.0, 0.0}, {1, 1.0, 0.0}, {2, 0.0, 1.0}}));
  GaitLibraryIndex b = std::move(a);
  EXPECT_NEAR(QueryGaitLibrary(b, 0.5, 0.0)[3], 0.5, 1e-12);
}

TEST(GaitLibraryIndexValidation, RejectsBadLibraries) {
  RawGaitLibrary empty;
  empty.dimension = 4;
  EXPECT_THROW(BuildGaitLibraryIndex(empty), Error);
  RawGaitLibrary dup = MakeLibrary({{1, 0.5, 0.1}, {1, 0.6, 0.1}});
  try {
    BuildGaitLibraryIndex(dup);
    FAIL() << "duplicate ids accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("id already used by sample 0"), std::string::npos) << e.what();
  }
  RawGaitLibrary nan = MakeLibrary({{1, 0.5, std::nan("")}});
  EXPECT_THROW(BuildGaitLibraryIndex(nan), Error);
  RawGaitLibrary short_values = MakeLibrary({{1, 0.5, 0.1}, {2, 0.6, 0.1}});
  short_values.samples[1].values.pop_back();
  try {
    BuildGaitLibraryIndex(short_values);
    FAIL() << "short values accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sample 1 (id 2): has 3 values"), std::string::npos) << e.what();
  }
  RawGaitLibrary bad_value = MakeLibrary({{1, 0.5, 0.1}});
  bad_value.samples[0].values[2] = INFINITY;
  EXPECT_THROW(BuildGaitLibraryIndex(bad_value), Error);
  RawGaitLibrary negative = MakeLibrary({{-1, 0.5, 0.1}});
  EXPECT_THROW(BuildGaitLibraryIndex(negative), Error);
  GaitLibraryBuildOptions options;
  options.merge_distance = -1.0;
  EXPECT_THROW(BuildGaitLibraryIndex(MakeLibrary({{1, 0.5, 0.1}}), options), Error);
  options.merge_distance = 0.0;
  options.min_axis_scale = 0.0;
  EXPECT_THROW(BuildGaitLibraryIndex(MakeLibrary({{1, 0.5, 0.1}}), options), Error);
}

TEST(LibraryQueryJobValidation, RejectsBadJobs) {
  const GaitLibraryIndex index = BuildGaitLibraryIndex(MakeLibrary({{0, 0.0, 0.0}, {1, 1.0, 0.0}, {2, 0.0, 1.0}}));
  std::vector<double> values(4);
  LibraryQueryJob job;
  std::string why;
  EXPECT_FALSE(job.Validate(&why));
  EXPECT_NE(why.find("no library index"), std::string::npos);
  job.index = &index;
  EXPECT_FALSE(job.Validate(&why));
  EXPECT_NE(why.find("no output values"), std::string::npos);
  job.values = values.data();
  job.values_size = 3;
  EXPECT_FALSE(job.Validate(&why));
  EXPECT_NE(why.find("holds 3 values"), std::string::npos);
  EXPECT_THROW(job.Run(), Error);
  job.values_size = 4;
  EXPECT_TRUE(job.Validate());
  job.step_height = std::nan("");
  EXPECT_FALSE(job.Validate(&why));
  EXPECT_NE(why.find("step height"), std::string::npos);
  EXPECT_THROW(job.Run(), Error);
}

}  // namespace
}  // namespace walktune
