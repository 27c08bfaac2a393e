#pragma once

// Private to native/src/library: the CGAL types behind GaitLibraryIndex. Kept out of the public header
// so that the bindings and other areas do not compile CGAL.

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <vector>

#include "walktune/library/gait_library_index.h"

namespace walktune {

namespace library_internal {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
// Vertex info: the site index (row of the flat values). Face info: the face's index in
// Impl::faces, which is what a QueryCursor stores.
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
using FaceBase = CGAL::Triangulation_face_base_with_info_2<int, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;
using Point = Kernel::Point_2;
using FaceHandle = Delaunay::Face_handle;
using VertexHandle = Delaunay::Vertex_handle;

}  // namespace library_internal

struct GaitLibraryIndex::Impl {
  // Normalised site positions, by site index.
  std::vector<Eigen::Vector2d> normalized;

  // kTriangulated: the triangulation of the normalised sites, every face (finite and infinite) by
  // index, and a grid over the sites' bounding box whose cells hold the face containing the cell's
  // centre. Starting a locate from the query's cell keeps the walk a few faces long whatever the
  // library's size, which a single fixed start face would not (its walk grows as sqrt(n)).
  library_internal::Delaunay dt;
  std::vector<library_internal::FaceHandle> faces;
  int grid_nx = 0;
  int grid_ny = 0;
  Eigen::Vector2d grid_origin = Eigen::Vector2d::Zero();
  Eigen::Vector2d grid_inv_cell = Eigen::Vector2d::Ones();
  std::vector<int> grid_faces;  // [iy * grid_nx + ix].

  // kTwoSites and kCollinear: sites sorted along the line origin + t * direction (normalised units).
  Eigen::Vector2d line_origin = Eigen::Vector2d::Zero();
  Eigen::Vector2d line_direction = Eigen::Vector2d::UnitX();
  std::vector<double> line_t;     // Ascending.
  std::vector<int> line_sites;    // Site index for each line_t.

  // Per site: whether it merges several samples (for kQueryMergedSite).
  std::vector<unsigned char> is_merged;
};

}  // namespace walktune
