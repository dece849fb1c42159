#include "silosense/optimize/pod_basis.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "silosense/io/errors.h"

namespace silosense::optimize {

PodBasis PodBasis::build(std::span<const io::HeightField> fields, int max_modes) {
  PodBasis basis;
  const auto n = static_cast<Eigen::Index>(fields.size());
  if (n == 0 || max_modes <= 0) return basis;
  const io::HeightField& first = fields[0];
  io::Problems problems;
  for (const io::HeightField& f : fields) {
    if (f.nx != first.nx || f.ny != first.ny || f.spacing_m != first.spacing_m ||
        f.origin_x_m != first.origin_x_m || f.origin_y_m != first.origin_y_m) {
      problems.add(fmt::format(
          "pod estimator: snapshot '{}/{}' has a {}x{} grid at spacing {} m, the first has {}x{} "
          "at "
          "{} m; surface modes need one grid (recompute the surfaces with one --spacing)",
          f.scenario_name, f.frame_name, f.nx, f.ny, f.spacing_m, first.nx, first.ny,
          first.spacing_m));
    }
  }
  problems.throw_if_any();

  // Nodes valid in every snapshot; a node NaN in any of them (outside the wall) is left out.
  const std::size_t cells = first.nx * first.ny;
  std::vector<std::size_t> valid;
  for (std::size_t c = 0; c < cells; ++c) {
    bool ok = true;
    for (const io::HeightField& f : fields) ok = ok && std::isfinite(f.height_m[c]);
    if (ok) valid.push_back(c);
  }
  Eigen::MatrixXd h(static_cast<Eigen::Index>(valid.size()), n);
  for (Eigen::Index s = 0; s < n; ++s) {
    const auto& hs = fields[static_cast<std::size_t>(s)].height_m;
    for (std::size_t v = 0; v < valid.size(); ++v)
      h(static_cast<Eigen::Index>(v), s) = hs[valid[v]];
  }
  const Eigen::VectorXd mean = h.rowwise().mean();
  h.colwise() -= mean;
  const double cell_area = first.spacing_m * first.spacing_m;
  const Eigen::MatrixXd gram = cell_area * (h.transpose() * h);

  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(gram);
  const Eigen::VectorXd values = eig.eigenvalues();  // ascending
  const double largest = values.size() > 0 ? values(values.size() - 1) : 0.0;
  std::vector<Eigen::Index> kept;
  for (Eigen::Index j = values.size() - 1; j >= 0; --j) {
    if (static_cast<int>(kept.size()) >= max_modes) break;
    if (values(j) <= 1e-12 * largest || values(j) <= 0.0) break;
    kept.push_back(j);
  }
  basis.coefficients_.resize(n, static_cast<Eigen::Index>(kept.size()));
  basis.energies_.resize(static_cast<Eigen::Index>(kept.size()));
  for (std::size_t m = 0; m < kept.size(); ++m) {
    const auto col = static_cast<Eigen::Index>(m);
    basis.energies_(col) = values(kept[m]);
    basis.coefficients_.col(col) = eig.eigenvectors().col(kept[m]) / std::sqrt(values(kept[m]));
  }
  return basis;
}

}  // namespace silosense::optimize
