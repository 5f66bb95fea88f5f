#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "geometry/crack.hpp"
#include "geometry/lattice.hpp"
#include "io/config.hpp"

using namespace mpspd;
using namespace mpspd::geometry;

TEST(Lattice, BoxHoldsSizeOverSpacingPointsPerSide) {
  auto box = make_box({0, 0, 0}, {0.2, 0.1, 0.3});
  auto pts = fill(*box, 0.01);
  EXPECT_EQ(pts.size(), 20u * 10u * 30u);
  for (const auto& p : pts) {
    // Points sit at cell centres (i + 1/2) dp.
    EXPECT_NEAR(std::fmod(p.x / 0.01, 1.0), 0.5, 1e-6);
    EXPECT_TRUE(box->contains(p));
  }
}

TEST(Lattice, TankShellLayersCountAndNumbering) {
  const double dp = 0.01;
  const Aabb inner{{0, 0, 0}, {0.1, 0.05, 0.08}};
  auto shell = make_tank_shell(inner, dp, 3, /*open_top=*/true);
  std::vector<Vec3> pts;
  std::vector<int> layer;
  fill_layers(*shell, dp, 3, pts, layer);
  // Outer box (16 x 11 x 11 cells up to the rim) minus the hollow (10 x 5 x 8).
  EXPECT_EQ(pts.size(), std::size_t(16 * 11 * 11 - 10 * 5 * 8));
  std::map<int, int> per_layer;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ++per_layer[layer[i]];
    EXPECT_FALSE(pts[i].x > 0 && pts[i].x < 0.1 && pts[i].y > 0 && pts[i].y < 0.05 && pts[i].z > 0);
  }
  EXPECT_EQ(per_layer.size(), 3u);
  // The first layer touches the hollow: the floor under it and the four side walls.
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec3& p = pts[i];
    const double gap = std::max({-p.x, p.x - 0.1, -p.y, p.y - 0.05, -p.z});
    EXPECT_EQ(layer[i], int(std::ceil(gap / dp - 1e-6))) << p.x << " " << p.y << " " << p.z;
  }
}

TEST(Shapes, CylinderAndSphereSignedDistance) {
  auto c = make_cylinder({0, 0, 0}, {0, 0, 1}, 0.5, 2.0);
  EXPECT_NEAR(c->signed_distance({0, 0, 1}), -0.5, 1e-12);
  EXPECT_NEAR(c->signed_distance({1, 0, 1}), 0.5, 1e-12);
  EXPECT_NEAR(c->signed_distance({0, 0, 3}), 1.0, 1e-12);
  auto s = make_sphere({1, 1, 1}, 0.25);
  EXPECT_NEAR(s->signed_distance({1, 1, 2}), 0.75, 1e-12);
  const double dp = 0.02;
  auto pts = fill(*s, dp);
  const double volume = pts.size() * dp * dp * dp, exact = 4.0 / 3.0 * M_PI * std::pow(0.25, 3);
  EXPECT_NEAR(volume / exact, 1.0, 0.03);
}

TEST(Shapes, ParseFromCaseWithErrors) {
  auto f = CaseFile::from_string(
      "a: {box: {min: [0, 0, 0], max: [1, 1, 1]}}\n"
      "b: {union: [{box: {min: [0, 0, 0], max: [2, 1, 1]}}], subtract: [{sphere: {center: [1, 0.5, 0.5], radius: 0.2}}]}\n"
      "c: {box: {min: [0, 0, 0], max: [1, -1, 1]}}\n"
      "d: {cube: {min: [0, 0, 0]}}\n",
      "shapes.yaml");
  auto root = f->root();
  EXPECT_TRUE(parse_shape(root.child("a"))->contains({0.5, 0.5, 0.5}));
  auto b = parse_shape(root.child("b"));
  EXPECT_FALSE(b->contains({1, 0.5, 0.5}));
  EXPECT_TRUE(b->contains({1.5, 0.1, 0.1}));
  try {
    parse_shape(root.child("c"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shapes.yaml:3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_shape(root.child("d")), InputError);
}

TEST(Crack, SegmentCrossing) {
  CrackSurface c{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};  // unit square in z = 0
  EXPECT_TRUE(c.crosses({0.5, 0.5, -0.1}, {0.5, 0.5, 0.1}));
  EXPECT_FALSE(c.crosses({1.5, 0.5, -0.1}, {1.5, 0.5, 0.1}));  // beside the rectangle
  EXPECT_FALSE(c.crosses({0.5, 0.5, 0.1}, {0.5, 0.5, 0.3}));   // same side
  EXPECT_FALSE(c.crosses({0.2, 0.5, 0.0}, {0.8, 0.5, 0.0}));   // lying in the plane
}
