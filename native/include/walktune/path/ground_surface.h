#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>
#include <vector>

// The ground a path walk stands on when it comes from the scene (docs/walk.md, "Ground from the
// scene"): a triangle mesh, or a regular height field turned into one, cast into from above. Metres,
// Z up, in the path's space.
namespace walktune {

// Steepest slope, along the foot's heading, that a planted foot is pitched to. A footprint on a
// steeper surface is refused (or, when the walk clamps, pitched to this and reported).
constexpr double kMaxGroundPitchDeg = 20.0;

struct GroundHit {
  bool hit = false;
  double z = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // Unit, pointing up (whatever the winding).
  int triangle = -1;                                   // Index into the input triangles.
};

class GroundSurface {
 public:
  // Validates and builds: every vertex finite, every index in range. Triangles with no area are
  // skipped (a scene's meshes hold them) and counted; vertical ones are kept but a vertical cast never
  // hits them. `source` names the input in errors (walktune::Error), e.g. "PATH.json: ground.mesh".
  static GroundSurface FromMesh(const std::vector<Eigen::Vector3d>& vertices,
                                const std::vector<std::array<int, 3>>& triangles, const std::string& source = "ground");
  // heights[i][j] is the ground at (origin.x + j * cell_m, origin.y + i * cell_m): rows run along +Y,
  // columns along +X. At least 2 x 2, rows of equal length, all finite; cell_m positive.
  static GroundSurface FromHeightField(const Eigen::Vector2d& origin, double cell_m,
                                       const std::vector<std::vector<double>>& heights,
                                       const std::string& source = "ground");

  // The highest surface point straight under (x, y) at or below `top`, with its normal; no hit where
  // no triangle covers (x, y) below `top`.
  GroundHit Cast(const Eigen::Vector2d& xy, double top = std::numeric_limits<double>::infinity()) const;

  int triangle_count() const { return int(triangles_.size()); }
  int skipped_triangles() const { return skipped_; }
  // Ground-plane bounds of the surface: min x, min y, max x, max y.
  const Eigen::Vector4d& bounds() const { return bounds_; }

 private:
  struct Triangle {
    Eigen::Vector3d a, b, c;
    Eigen::Vector3d normal;  // Unit, up.
    int index = 0;
  };
  std::vector<Triangle> triangles_;
  int skipped_ = 0;
  // A uniform grid over the ground plane; each cell lists the triangles whose bounds overlap it.
  Eigen::Vector4d bounds_ = Eigen::Vector4d::Zero();
  double cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<int> cell_start_;  // nx_ * ny_ + 1 offsets into cell_items_.
  std::vector<int> cell_items_;
};

}  // namespace walktune
