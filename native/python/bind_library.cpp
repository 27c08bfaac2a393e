// The gait library index: built from sample ids, sites and value rows (numpy), queried one point at a
// time (a dict for the CLI) or along a whole path (arrays, GIL released, one cursor for the path).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>

#include "bindings.h"
#include "walktune/error.h"
#include "walktune/library/gait_library_index.h"
#include "walktune/library/library_query_job.h"

namespace py = pybind11;

namespace walktune::python {
namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IntArray = py::array_t<int, py::array::c_style | py::array::forcecast>;

InterpolationMethod ParseMethod(const std::string& name) {
  if (name == "barycentric") return InterpolationMethod::kBarycentric;
  if (name == "natural" || name == "natural_neighbor" || name == "natural_neighbour") {
    return InterpolationMethod::kNaturalNeighbor;
  }
  throw Error("library query: unknown interpolation method '" + name +
              "' (expected 'barycentric' or 'natural')");
}

py::list FlagNames(std::uint32_t flags) {
  static const std::pair<QueryFlag, const char*> kNames[] = {
      {kQueryOutsideHull, "outside_hull"}, {kQuerySingleSite, "single_site"},
      {kQueryTwoSites, "two_sites"},       {kQueryCollinear, "collinear"},
      {kQueryOnVertex, "on_vertex"},       {kQueryOnEdge, "on_edge"},
      {kQueryMergedSite, "merged_site"},   {kQueryNaturalFellBack, "natural_fell_back_to_barycentric"}};
  py::list out;
  for (const auto& [flag, name] : kNames) {
    if (flags & flag) out.append(name);
  }
  return out;
}

GaitLibraryIndex Build(const IntArray& ids, const DoubleArray& sites, const DoubleArray& values,
                       double merge_distance, double min_axis_scale) {
  if (ids.ndim() != 1) throw Error("gait library: ids must be a 1-D array");
  const py::ssize_t n = ids.shape(0);
  if (sites.ndim() != 2 || sites.shape(0) != n || sites.shape(1) != 2) {
    throw Error("gait library: sites must be an (n, 2) array of (step length, step height) with n = " +
                std::to_string(n) + " (one row per id)");
  }
  if (values.ndim() != 2 || values.shape(0) != n) {
    throw Error("gait library: values must be an (n, dimension) array with n = " + std::to_string(n));
  }
  RawGaitLibrary raw;
  raw.dimension = int(values.shape(1));
  raw.samples.resize(size_t(n));
  const double* s = sites.data();
  const double* v = values.data();
  for (py::ssize_t i = 0; i < n; ++i) {
    RawGaitSample& sample = raw.samples[size_t(i)];
    sample.id = ids.data()[i];
    sample.step_length = s[2 * i];
    sample.step_height = s[2 * i + 1];
    sample.values.assign(v + i * raw.dimension, v + (i + 1) * raw.dimension);
  }
  GaitLibraryBuildOptions options;
  options.merge_distance = merge_distance;
  options.min_axis_scale = min_axis_scale;
  return BuildGaitLibraryIndex(raw, options);
}

template <typename T>
py::array_t<T> Array2(const std::vector<T>& flat, py::ssize_t rows, py::ssize_t cols) {
  py::array_t<T> out({rows, cols});
  std::copy(flat.begin(), flat.end(), out.mutable_data());
  return out;
}

}  // namespace

void BindLibrary(py::module_& m) {
  py::class_<QueryCursor>(m, "LibraryQueryCursor",
                          "Remembers the last face a query ended in, so queries along a path start near "
                          "the answer. Only a hint: results are the same without it.")
      .def(py::init<>())
      .def("reset", &QueryCursor::Reset);

  py::class_<GaitLibraryIndex>(m, "GaitLibraryIndex",
                               "Delaunay triangulation of gait samples over (step length, step height) in "
                               "leg lengths, interpolating their value rows.")
      .def(py::init(&Build), py::arg("ids"), py::arg("sites"), py::arg("values"),
           py::arg("merge_distance") = GaitLibraryBuildOptions().merge_distance,
           py::arg("min_axis_scale") = GaitLibraryBuildOptions().min_axis_scale,
           "Builds the index. ids: (n,) ints; sites: (n, 2) step length and height in leg lengths; values: "
           "(n, d). Sites closer than merge_distance (normalised units) are merged.")
      .def_property_readonly("dimension", &GaitLibraryIndex::dimension)
      .def_property_readonly("site_count", &GaitLibraryIndex::site_count)
      .def_property_readonly("shape", [](const GaitLibraryIndex& ix) { return LibraryShapeName(ix.shape()); })
      .def_property_readonly("normalization",
                             [](const GaitLibraryIndex& ix) {
                               const SiteNormalization& n = ix.normalization();
                               py::dict d;
                               d["method"] = "mean_std";
                               d["center"] = py::make_tuple(n.center.x(), n.center.y());
                               d["scale"] = py::make_tuple(n.scale.x(), n.scale.y());
                               return d;
                             })
      .def_property_readonly("merges",
                             [](const GaitLibraryIndex& ix) {
                               py::list out;
                               for (const SiteMerge& mg : ix.merges()) {
                                 py::dict d;
                                 d["kept_id"] = mg.kept_id;
                                 d["merged_ids"] = mg.merged_ids;
                                 d["site"] = py::make_tuple(mg.site.x(), mg.site.y());
                                 d["spread"] = mg.spread;
                                 out.append(d);
                               }
                               return out;
                             })
      .def_property_readonly("site_ids",
                             [](const GaitLibraryIndex& ix) {
                               py::array_t<int> out(ix.site_count());
                               std::copy(ix.site_ids().begin(), ix.site_ids().end(), out.mutable_data());
                               return out;
                             })
      .def_property_readonly("sites",
                             [](const GaitLibraryIndex& ix) {
                               py::array_t<double> out({py::ssize_t(ix.site_count()), py::ssize_t(2)});
                               double* o = out.mutable_data();
                               for (int i = 0; i < ix.site_count(); ++i) {
                                 o[2 * i] = ix.sites()[size_t(i)].x();
                                 o[2 * i + 1] = ix.sites()[size_t(i)].y();
                               }
                               return out;
                             })
      .def_property_readonly("site_values",
                             [](const GaitLibraryIndex& ix) {
                               py::array_t<double> out({py::ssize_t(ix.site_count()), py::ssize_t(ix.dimension())});
                               if (ix.site_count() > 0 && ix.dimension() > 0) {
                                 std::copy(ix.site_values(0), ix.site_values(0) + size_t(ix.site_count()) * ix.dimension(),
                                           out.mutable_data());
                               }
                               return out;
                             })
      .def("find_site", &GaitLibraryIndex::FindSite, py::arg("id"),
           "Site index of a sample id (merged ids give their site), -1 when unknown.")
      .def("edges",
           [](const GaitLibraryIndex& ix) {
             std::vector<int> flat;
             for (const auto& e : ix.Edges()) flat.insert(flat.end(), e.begin(), e.end());
             return Array2(flat, py::ssize_t(flat.size() / 2), 2);
           },
           "Triangulation edges as an (E, 2) array of site indices.")
      .def("triangles",
           [](const GaitLibraryIndex& ix) {
             std::vector<int> flat;
             for (const auto& t : ix.Triangles()) flat.insert(flat.end(), t.begin(), t.end());
             return Array2(flat, py::ssize_t(flat.size() / 3), 3);
           },
           "Triangles as a (T, 3) array of site indices, counter-clockwise.")
      .def("hull", &GaitLibraryIndex::Hull, "Convex hull as site indices, counter-clockwise.")
      .def("query",
           [](const GaitLibraryIndex& ix, double step_length, double step_height, const std::string& method,
              QueryCursor* cursor) {
             py::array_t<double> values(ix.dimension());
             LibraryQueryResult result;
             LibraryQueryJob job;
             job.index = &ix;
             job.step_length = step_length;
             job.step_height = step_height;
             job.method = ParseMethod(method);
             job.cursor = cursor;
             job.values = values.mutable_data();
             job.values_size = ix.dimension();
             job.result = &result;
             job.Run();
             py::dict d;
             d["values"] = values;
             d["sample_ids"] = result.sample_ids;
             d["site_indices"] = result.site_indices;
             d["weights"] = result.weights;
             d["flags"] = FlagNames(result.flags);
             d["outside_hull"] = result.has(kQueryOutsideHull);
             d["hull_distance"] = result.hull_distance;
             d["answered_at"] = py::make_tuple(result.answered_at.x(), result.answered_at.y());
             return d;
           },
           py::arg("step_length"), py::arg("step_height"), py::arg("method") = "barycentric",
           py::arg("cursor") = nullptr,
           "One query (leg lengths). Returns a dict: values, sample_ids, site_indices, weights, flags, "
           "outside_hull, hull_distance (leg lengths), answered_at.")
      .def("query_path",
           [](const GaitLibraryIndex& ix, const DoubleArray& points, const std::string& method) {
             if (points.ndim() != 2 || points.shape(1) != 2) {
               throw Error("library query: points must be a (k, 2) array of (step length, step height)");
             }
             const py::ssize_t k = points.shape(0);
             const InterpolationMethod parsed = ParseMethod(method);
             py::array_t<double> values({k, py::ssize_t(ix.dimension())});
             py::array_t<double> distance(k);
             py::array_t<std::uint32_t> flags(k);
             const double* p = points.data();
             double* v = values.mutable_data();
             double* dist = distance.mutable_data();
             std::uint32_t* fl = flags.mutable_data();
             {
               py::gil_scoped_release release;
               QueryCursor cursor;
               LibraryQueryResult result;
               LibraryQueryJob job;
               job.index = &ix;
               job.method = parsed;
               job.cursor = &cursor;
               job.values_size = ix.dimension();
               job.result = &result;
               for (py::ssize_t i = 0; i < k; ++i) {
                 job.step_length = p[2 * i];
                 job.step_height = p[2 * i + 1];
                 job.values = v + i * ix.dimension();
                 job.Run();
                 dist[i] = result.hull_distance;
                 fl[i] = result.flags;
               }
             }
             return py::make_tuple(values, distance, flags);
           },
           py::arg("points"), py::arg("method") = "barycentric",
           "Queries a sequence of points with one cursor. Returns (values (k, d), hull_distance (k,), "
           "flags (k,) as QueryFlag bits: 1 outside hull, 2 single site, 4 two sites, 8 collinear, "
           "16 on vertex, 32 on edge, 64 merged site, 128 natural neighbour fell back to barycentric).");
}

}  // namespace walktune::python
