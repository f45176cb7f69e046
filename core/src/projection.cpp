// Projection to the floor plane (paper §III-A-1).
#include "thermo/core/projection.h"

namespace thermo::core {

std::vector<Eigen::Vector2d> ProjectToFloor(const std::vector<Eigen::Vector3f>& points,
                                            const std::vector<std::uint32_t>& indices) {
  // p' = p − (p·n) n with n = e_z: the z component vanishes, x and y stay.
  std::vector<Eigen::Vector2d> points_floor(indices.size());
  for (std::size_t i = 0; i < indices.size(); ++i) {
    const Eigen::Vector3f& p = points[indices[i]];
    points_floor[i] = Eigen::Vector2d(p.x(), p.y());
  }
  return points_floor;
}

std::vector<Eigen::Vector2d> ProjectNormalsToFloor(const std::vector<Eigen::Vector3f>& normals,
                                                   const std::vector<std::uint32_t>& indices) {
  std::vector<Eigen::Vector2d> normals_floor(indices.size(), Eigen::Vector2d::Zero());
  for (std::size_t i = 0; i < indices.size(); ++i) {
    const Eigen::Vector3f& n = normals[indices[i]];
    const Eigen::Vector2d horizontal(n.x(), n.y());
    const double norm = horizontal.norm();
    if (norm > 0.2) normals_floor[i] = horizontal / norm;
  }
  return normals_floor;
}

}  // namespace thermo::core
