#pragma once
// Elastic and fracture constants of one PD body, and the relations between
// them that the models need (spec section 2; Madenci and Oterkus 2014).
#include <string>

namespace mpspd::pd {

enum class Model { osb, bb };  // linear peridynamic solid (state-based) or bond-based

struct Material {
  double density = 0;        // kg/m^3
  double youngs_modulus = 0; // Pa
  double poisson_ratio = 0;
  double fracture_energy = 0;   // G0, J/m^2 (0 = not given)
  double critical_stretch = 0;  // s0 (0 = not given; infinite = no fracture)

  double bulk_modulus() const { return youngs_modulus / (3 * (1 - 2 * poisson_ratio)); }
  double shear_modulus() const { return youngs_modulus / (2 * (1 + poisson_ratio)); }
  /// P-wave (constrained) modulus K + 4 mu / 3: sets the longitudinal wave speed.
  double p_wave_modulus() const { return bulk_modulus() + 4 * shear_modulus() / 3; }
};

/// Critical stretch of the state-based model from G0 (paper eq 21).
double critical_stretch_osb(const Material& m, double horizon);
/// Critical stretch of the bond-based model from G0: s0 = sqrt(5 G0 / (9 K delta)).
double critical_stretch_bb(const Material& m, double horizon);
double critical_stretch(Model model, const Material& m, double horizon);

}  // namespace mpspd::pd
