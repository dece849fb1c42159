#pragma once
// A material: every property any contact model may read, in SI units. A model checks only the
// properties it uses (its Params::check), so one scenario format serves all models.
// Walls use materials too; a wall's density is ignored. Infinite stiffness or Young's modulus
// (TOML `inf`) means a rigid body: the series rules below then give the particle's own value.
#include <limits>
#include <string>

#include "silosense/io/errors.h"
#include "silosense/io/snapshot.h"

namespace silosense::dem {

struct Material {
  std::string name;
  double density = 0.0;               // kg/m^3
  double kn = 0.0;                    // N/m, linear_pfc normal stiffness
  double ks = 0.0;                    // N/m, linear_pfc shear stiffness
  double friction = 0.0;              // Coulomb coefficient
  double damping_normal = 0.0;        // linear_pfc viscous damping, fraction of critical
  double damping_shear = 0.0;         // linear_pfc viscous damping, fraction of critical
  double young_modulus = 0.0;         // Pa, hertz_mindlin
  double poisson_ratio = 0.0;         // hertz_mindlin
  double restitution = 1.0;           // hertz_mindlin, normal coefficient of restitution
  double rolling_friction = 0.0;      // rolling_epsd coefficient mu_r (dimensionless)
  double rolling_damping = 0.0;       // rolling_epsd damping, fraction of critical
  double bond_normal_strength = 0.0;  // N, linear_pfc+bond tensile strength (0: none)
  double bond_shear_strength = 0.0;   // N, linear_pfc+bond shear strength (0: none)

  io::MaterialRecord record() const;
};

// Options that apply to every pair of a run, whatever the model.
struct ModelOptions {
  // false (default): the total normal force is clamped at >= 0, so the viscous part cannot pull
  // separating spheres together (PFC dashpot mode 1, LIGGGHTS' default). true: the linear
  // dashpot may turn the force attractive, which gives the textbook restitution formula.
  bool normal_tension = false;
  // The linear model evaluates touching contacts several at a time in vector lanes, with the
  // same bits as one at a time: 0 takes the widest this CPU has (8 with AVX-512, 4 with AVX,
  // else 2); 1, 2, 4 or 8 ask for that many (at most the widest), for the test that compares them.
  int pair_lanes = 0;
};

// "material.NAME.KEY = value is out of range: rule" lines for the model's checks.
void check_range(io::Problems& problems, const Material& m, const char* key, double value,
                 double min, double max, bool min_open, bool max_open);

// Combination rules shared by the models.
inline double series(double a, double b) {
  // Springs in series (PFC): k = k1 k2 / (k1 + k2); an infinite spring is rigid.
  if (a == std::numeric_limits<double>::infinity()) return b;
  if (b == std::numeric_limits<double>::infinity()) return a;
  return a * b / (a + b);
}
inline double mean(double a, double b) { return 0.5 * (a + b); }

}  // namespace silosense::dem
