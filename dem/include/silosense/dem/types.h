#pragma once
// Vector type of the engine. Eigen's fixed 3-vector is not vectorised (24 bytes, no alignment
// requirement), so it can live in std::vector without aligned allocators.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace silosense::dem {

using Vec3 = Eigen::Vector3d;

}  // namespace silosense::dem
