// Query time of the gait library (C++ core): 10, 100 and 1000 random samples with the walk's 194
// values each, barycentric and natural neighbour, queries along a path with and without a cursor
// (without one, the locate starts from the index's grid of start faces), and scattered queries.
// Prints one table; the design's target is <= 1 us per query at 1000 samples.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "walktune/library/gait_library_index.h"
#include "walktune/library/library_query_job.h"

namespace {

using walktune::InterpolationMethod;

constexpr int kDimension = 194;
// Many short runs, best kept: on a shared machine the minimum is the figure least disturbed by others.
constexpr int kRepetitions = 25;
constexpr int kQueriesPerRun = 20000;

walktune::GaitLibraryIndex MakeIndex(int sample_count, std::mt19937& rng) {
  // Sites spread like real walks in leg lengths: step length 0.4..1.0, step height 0.02..0.16.
  std::uniform_real_distribution<double> ux(0.4, 1.0), uy(0.02, 0.16), uv(-1.0, 1.0);
  walktune::RawGaitLibrary raw;
  raw.dimension = kDimension;
  for (int i = 0; i < sample_count; ++i) {
    walktune::RawGaitSample s;
    s.id = i;
    s.step_length = ux(rng);
    s.step_height = uy(rng);
    s.values.resize(kDimension);
    for (double& v : s.values) v = uv(rng);
    raw.samples.push_back(std::move(s));
  }
  return walktune::BuildGaitLibraryIndex(raw);
}

// A slow wandering path over the sampled region, as the steps of a walk along a curve would be.
std::vector<Eigen::Vector2d> MakePath(int count) {
  std::vector<Eigen::Vector2d> path(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) {
    const double s = double(i) / count;
    path[size_t(i)] = Eigen::Vector2d(0.7 + 0.28 * std::sin(2 * M_PI * 7 * s),
                                      0.09 + 0.065 * std::sin(2 * M_PI * 11 * s + 0.3));
  }
  return path;
}

std::vector<Eigen::Vector2d> MakeScattered(int count, std::mt19937& rng) {
  std::uniform_real_distribution<double> ux(0.4, 1.0), uy(0.02, 0.16);
  std::vector<Eigen::Vector2d> points(static_cast<size_t>(count));
  for (auto& p : points) p = Eigen::Vector2d(ux(rng), uy(rng));
  return points;
}

// CPU time of this thread, so that time the scheduler gives to other processes on a shared machine is
// not counted; the best of many short runs then also drops runs disturbed by cache pollution.
double ThreadSeconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// Nanoseconds per query, best of kRepetitions runs.
double TimeQueries(const walktune::GaitLibraryIndex& index, const std::vector<Eigen::Vector2d>& queries,
                   InterpolationMethod method, bool use_cursor, double* checksum) {
  std::vector<double> values(kDimension);
  walktune::LibraryQueryResult result;
  walktune::QueryCursor cursor;
  walktune::LibraryQueryJob job;
  job.index = &index;
  job.method = method;
  job.values = values.data();
  job.values_size = kDimension;
  job.result = &result;
  job.cursor = use_cursor ? &cursor : nullptr;
  double best = 1e300;
  for (int rep = 0; rep < kRepetitions; ++rep) {
    cursor.Reset();
    const double start = ThreadSeconds();
    for (const Eigen::Vector2d& q : queries) {
      job.step_length = q.x();
      job.step_height = q.y();
      job.Run();
      *checksum += values[0];
    }
    const double stop = ThreadSeconds();
    best = std::min(best, 1e9 * (stop - start) / double(queries.size()));
  }
  return best;
}

}  // namespace

int main() {
  std::mt19937 rng(20240611);
  const std::vector<Eigen::Vector2d> path = MakePath(kQueriesPerRun);
  const std::vector<Eigen::Vector2d> scattered = MakeScattered(kQueriesPerRun, rng);
  double checksum = 0.0;
  std::printf("walktune gait library query, %d values per sample, ns of thread CPU time per query (best of %d runs of %zu)\n",
              kDimension, kRepetitions, path.size());
  std::printf("%8s  %-12s  %14s  %14s  %14s\n", "samples", "method", "path+cursor", "path no hint",
              "scattered");
  for (int n : {10, 100, 1000}) {
    const walktune::GaitLibraryIndex index = MakeIndex(n, rng);
    for (InterpolationMethod method :
         {InterpolationMethod::kBarycentric, InterpolationMethod::kNaturalNeighbor}) {
      const double with_cursor = TimeQueries(index, path, method, true, &checksum);
      const double without = TimeQueries(index, path, method, false, &checksum);
      const double spread = TimeQueries(index, scattered, method, false, &checksum);
      std::printf("%8d  %-12s  %14.1f  %14.1f  %14.1f\n", n, walktune::InterpolationMethodName(method),
                  with_cursor, without, spread);
    }
  }
  std::printf("(checksum %.6g; target <= 1000 ns per query at 1000 samples)\n", checksum);
  return 0;
}
