#include "pd/material.hpp"

#include <cmath>

namespace mpspd::pd {

double critical_stretch_osb(const Material& m, double horizon) {
  const double K = m.bulk_modulus(), mu = m.shear_modulus();
  const double stiffness = 3 * mu + std::pow(0.75, 4) * (K - 5 * mu / 3);
  return std::sqrt(m.fracture_energy / (stiffness * horizon));
}

double critical_stretch_bb(const Material& m, double horizon) {
  return std::sqrt(5 * m.fracture_energy / (9 * m.bulk_modulus() * horizon));
}

double critical_stretch(Model model, const Material& m, double horizon) {
  return model == Model::osb ? critical_stretch_osb(m, horizon) : critical_stretch_bb(m, horizon);
}

}  // namespace mpspd::pd
