#pragma once
// Surface modes (proper orthogonal decomposition) of a training set of height fields, by the
// snapshot method: the n x n Gram matrix of the centred fields G = Hc^T W Hc (W = cell areas)
// gives modes phi_j = Hc u_j / sigma_j. Everything a layout needs then follows from the training
// snapshots' readings at that layout and their volumes (mode values at the sensors =
// readings^T u_j / sigma_j, integral of a mode = volumes^T u_j / sigma_j), so the basis is built
// once per training set and a candidate layout costs O(n k m).
#include <Eigen/Core>
#include <span>

#include "silosense/io/height_field.h"

namespace silosense::optimize {

class PodBasis {
 public:
  // All fields must share one grid (origin, spacing, nx, ny): throws io::InputError otherwise.
  // Keeps at most max_modes modes, dropping those with sigma^2 below 1e-12 of the largest.
  static PodBasis build(std::span<const io::HeightField> fields, int max_modes);

  // n x m: column j is u_j / sigma_j, the combination of centred training snapshots forming
  // mode j (unit norm over the floor).
  const Eigen::MatrixXd& coefficients() const { return coefficients_; }
  const Eigen::VectorXd& energies() const { return energies_; }  // sigma_j^2, descending
  int modes() const { return static_cast<int>(coefficients_.cols()); }
  Eigen::Index snapshots() const { return coefficients_.rows(); }

 private:
  Eigen::MatrixXd coefficients_;
  Eigen::VectorXd energies_;
};

}  // namespace silosense::optimize
