// PCA normals: planes and a sphere against their analytic normals, the
// orientation towards the origin, and independence of the thread count.
#include "thermo/core/normals.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace thermo::core {
namespace {

TEST(NormalsTest, NoisyPlaneGivesItsNormalFacingTheOrigin) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.002);
  const Eigen::Vector3d normal = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const Eigen::Vector3d u = normal.unitOrthogonal(), v = normal.cross(u);
  const Eigen::Vector3d base = 2.0 * normal;  // plane n·p = 2: the origin is on the −n side
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 5000; ++i)
    points.push_back(
        (base + uniform(rng) * u + uniform(rng) * v + noise(rng) * normal).cast<float>());
  const NormalResult result = EstimateNormals(points, NormalOptions());
  ASSERT_EQ(result.normals.size(), points.size());
  // Every normal faces the origin; with 2 mm noise over ~5 cm neighbourhoods
  // the mean error is about a degree and the worst stays well below 20°.
  double worst = 1.0, mean_angle = 0.0;
  for (const Eigen::Vector3f& n : result.normals) {
    const double c = -n.cast<double>().dot(normal);
    worst = std::min(worst, c);
    mean_angle += std::acos(std::min(1.0, c)) * 180.0 / 3.14159265358979;
  }
  mean_angle /= static_cast<double>(points.size());
  EXPECT_GT(worst, std::cos(20.0 * 3.14159265 / 180.0));
  EXPECT_LT(mean_angle, 2.0);
}

TEST(NormalsTest, SphereNormalsAreRadialAndThreadCountDoesNotMatter) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d d(gauss(rng), gauss(rng), gauss(rng));
    points.push_back((3.0 * d.normalized()).cast<float>());
  }
  NormalOptions one;
  one.threads = 1;
  NormalOptions two;
  two.threads = 2;
  NormalOptions three;
  three.threads = 3;
  const NormalResult a = EstimateNormals(points, one);
  const NormalResult b = EstimateNormals(points, two);
  const NormalResult c = EstimateNormals(points, three);
  for (std::size_t i = 0; i < points.size(); ++i) {
    ASSERT_EQ(a.normals[i], b.normals[i]);  // bitwise identical
    ASSERT_EQ(a.normals[i], c.normals[i]);
    ASSERT_EQ(a.curvature[i], c.curvature[i]);
    // Inside a sphere the origin-facing normal is −p/|p|.
    EXPECT_GT(-a.normals[i].dot(points[i].normalized()), 0.99f);
    EXPECT_LT(a.curvature[i], 0.01f);
  }
}

TEST(NormalsTest, DegenerateInputsGiveZeroNormalsAndOptionsAreChecked) {
  std::vector<Eigen::Vector3f> same(10, Eigen::Vector3f(1, 2, 3));
  const NormalResult result = EstimateNormals(same, NormalOptions());
  for (const Eigen::Vector3f& n : result.normals) EXPECT_EQ(n, Eigen::Vector3f::Zero());
  EXPECT_TRUE(EstimateNormals({}, NormalOptions()).normals.empty());
  NormalOptions bad;
  bad.k_neighbours = 2;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("k_neighbours"), std::string::npos);
}

}  // namespace
}  // namespace thermo::core
