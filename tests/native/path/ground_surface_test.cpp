#include "walktune/path/ground_surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>

#include "walktune/error.h"

// The vertical cast into the ground from the scene: heights and normals of known surfaces, the highest
// surface below the top, the grid agreeing with a cast over every triangle, and inputs refused by name.
namespace walktune {
namespace {

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(GroundSurface, CastsOntoATiltedTriangleWhateverItsWinding) {
  // The plane z = 0.1 x + 0.2 y + 1, wound clockwise seen from above.
  auto z = [](double x, double y) { return 0.1 * x + 0.2 * y + 1.0; };
  const std::vector<Eigen::Vector3d> v = {{0, 0, z(0, 0)}, {0, 4, z(0, 4)}, {4, 0, z(4, 0)}};
  const GroundSurface g = GroundSurface::FromMesh(v, {{0, 1, 2}});
  const GroundHit hit = g.Cast({1.0, 0.5});
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.z, z(1.0, 0.5), 1e-12);
  const Eigen::Vector3d expected = Eigen::Vector3d(-0.1, -0.2, 1.0).normalized();
  EXPECT_NEAR((hit.normal - expected).norm(), 0.0, 1e-12);
  EXPECT_EQ(hit.triangle, 0);
  EXPECT_FALSE(g.Cast({3.0, 3.0}).hit);   // Beyond the hypotenuse.
  EXPECT_FALSE(g.Cast({-0.1, 1.0}).hit);  // Outside the bounds.
  EXPECT_FALSE(g.Cast({1.0, 0.5}, z(1.0, 0.5) - 0.01).hit);  // Above the top.
}

TEST(GroundSurface, HighestSurfaceBelowTheTopAndSharedEdgesHit) {
  // A floor at 0 and a block top at 0.3 over x in [1, 2], both two triangles sharing a diagonal.
  const std::vector<Eigen::Vector3d> v = {{0, 0, 0},     {3, 0, 0},     {3, 3, 0},     {0, 3, 0},
                                          {1, 1, 0.3},   {2, 1, 0.3},   {2, 2, 0.3},   {1, 2, 0.3}};
  const GroundSurface g = GroundSurface::FromMesh(v, {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}});
  EXPECT_NEAR(g.Cast({1.5, 1.5}).z, 0.3, 1e-12);        // On the block's diagonal.
  EXPECT_NEAR(g.Cast({1.5, 1.5}, 0.2).z, 0.0, 1e-12);   // Under the block, below a top of 0.2.
  EXPECT_NEAR(g.Cast({0.5, 0.5}).z, 0.0, 1e-12);        // On the floor's diagonal.
  EXPECT_NEAR(g.Cast({2.5, 0.5}).z, 0.0, 1e-12);
  EXPECT_EQ(g.triangle_count(), 4);
}

TEST(GroundSurface, HeightFieldIsExactOnAPlaneAndRowsRunAlongY) {
  std::vector<std::vector<double>> h(5, std::vector<double>(7));
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 7; ++j) h[size_t(i)][size_t(j)] = 0.05 * (2.0 + 0.5 * j) + 0.1 * (-1.0 + 0.5 * i);
  const GroundSurface g = GroundSurface::FromHeightField({2.0, -1.0}, 0.5, h);
  EXPECT_EQ(g.triangle_count(), 4 * 6 * 2);
  for (double x : {2.0, 2.3, 3.77, 5.0})
    for (double y : {-1.0, -0.2, 0.6, 1.0}) {
      const GroundHit hit = g.Cast({x, y});
      ASSERT_TRUE(hit.hit) << x << ", " << y;
      EXPECT_NEAR(hit.z, 0.05 * x + 0.1 * y, 1e-12);
      EXPECT_NEAR((hit.normal - Eigen::Vector3d(-0.05, -0.1, 1.0).normalized()).norm(), 0.0, 1e-12);
    }
  EXPECT_FALSE(g.Cast({1.99, 0.0}).hit);
  EXPECT_FALSE(g.Cast({3.0, 1.01}).hit);
}

TEST(GroundSurface, GridAgreesWithACastOverEveryTriangle) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<int, 3>> t;
  for (int k = 0; k < 400; ++k) {  // Scattered triangles of all sizes, overlapping.
    const Eigen::Vector2d c(10.0 * u(rng), 6.0 * u(rng));
    const double r = 0.05 + 2.0 * u(rng) * u(rng);
    for (int i = 0; i < 3; ++i) {
      const double a = 2.0 * M_PI * u(rng);
      v.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a), u(rng));
    }
    t.push_back({3 * k, 3 * k + 1, 3 * k + 2});
  }
  const GroundSurface g = GroundSurface::FromMesh(v, t);
  int hits = 0;
  for (int n = 0; n < 3000; ++n) {
    const Eigen::Vector2d p(-1.0 + 12.0 * u(rng), -1.0 + 8.0 * u(rng));
    const double top = n % 3 == 0 ? 0.5 : std::numeric_limits<double>::infinity();
    // The reference: every triangle on its own.
    bool ref_hit = false;
    double ref_z = -1e300;
    for (size_t k = 0; k < t.size(); ++k) {
      const GroundSurface one = GroundSurface::FromMesh({v[size_t(t[k][0])], v[size_t(t[k][1])], v[size_t(t[k][2])]},
                                                        {{0, 1, 2}});
      const GroundHit h = one.Cast(p, top);
      if (h.hit && h.z > ref_z) {
        ref_hit = true;
        ref_z = h.z;
      }
    }
    const GroundHit hit = g.Cast(p, top);
    ASSERT_EQ(hit.hit, ref_hit) << p.transpose();
    if (ref_hit) {
      EXPECT_DOUBLE_EQ(hit.z, ref_z);
      ++hits;
    }
  }
  EXPECT_GT(hits, 1000);
  EXPECT_EQ(g.triangle_count(), 400);
}

TEST(GroundSurface, RefusesBadInputByNameAndSkipsTrianglesWithNoArea) {
  const std::vector<Eigen::Vector3d> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}};
  EXPECT_NE(MessageOf([&] { GroundSurface::FromMesh(v, {{0, 1, 2}, {0, 1, 4}}, "p.json: ground.mesh"); })
                .find("p.json: ground.mesh: triangles[1][2] = 4 is not a vertex index (there are 4 vertices)"),
            std::string::npos);
  std::vector<Eigen::Vector3d> bad = v;
  bad[3].y() = std::nan("");
  EXPECT_NE(MessageOf([&] { GroundSurface::FromMesh(bad, {{0, 1, 2}}, "g"); }).find("g: vertices[3] is not a finite"),
            std::string::npos);
  const GroundSurface g = GroundSurface::FromMesh(v, {{0, 1, 2}, {0, 1, 3}, {2, 2, 1}});  // Two collinear.
  EXPECT_EQ(g.triangle_count(), 1);
  EXPECT_EQ(g.skipped_triangles(), 2);
  EXPECT_NE(MessageOf([&] { GroundSurface::FromMesh(v, {{0, 1, 3}}, "g"); }).find("all 1 triangles have no area"),
            std::string::npos);
  EXPECT_NE(MessageOf([&] { GroundSurface::FromMesh(v, {}, "g"); }).find("g: triangles: no triangles"),
            std::string::npos);
  EXPECT_NE(MessageOf([&] { GroundSurface::FromHeightField({0, 0}, 0.5, {{0, 0}, {0, 0, 0}}, "h"); })
                .find("h: heights[1] holds 3 values"),
            std::string::npos);
  EXPECT_NE(MessageOf([&] { GroundSurface::FromHeightField({0, 0}, 0.5, {{0, 0}, {0, std::nan("")}}, "h"); })
                .find("h: heights[1][1] is not a finite number"),
            std::string::npos);
  EXPECT_NE(MessageOf([&] { GroundSurface::FromHeightField({0, 0}, 0.0, {{0, 0}, {0, 0}}, "h"); })
                .find("h: cell_m must be a positive"),
            std::string::npos);
  EXPECT_NE(MessageOf([&] { GroundSurface::FromHeightField({0, 0}, 1.0, {{0, 0}}, "h"); }).find("at least 2 rows"),
            std::string::npos);
}

}  // namespace
}  // namespace walktune
