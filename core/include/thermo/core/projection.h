// Stage 2 of the paper's pre-processing (§III-A-1, "From 3D to 2D"): project
// points onto the floor plane, p' = p − (p·n) n with n = (0, 0, 1), which in
// frame D (z up) keeps (x, y).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace thermo::core {

// The (x, y) of points[indices[i]] for every i. Precondition: indices valid.
std::vector<Eigen::Vector2d> ProjectToFloor(const std::vector<Eigen::Vector3f>& points,
                                            const std::vector<std::uint32_t>& indices);

// The horizontal part of each selected normal, normalised; (0, 0) when the
// normal is (nearly) vertical or zero.
std::vector<Eigen::Vector2d> ProjectNormalsToFloor(const std::vector<Eigen::Vector3f>& normals,
                                                   const std::vector<std::uint32_t>& indices);

}  // namespace thermo::core
