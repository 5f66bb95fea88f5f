#include "coupling/subcycling.hpp"

#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"

namespace mpspd::coupling {

SubCycler::SubCycler(double dt_fluid, double dt_structure, const std::string& fluid_key,
                     const std::string& structure_key) {
  if (!(dt_fluid > 0) || !(dt_structure > 0))
    throw InputError(fmt::format("sub-cycling: {} ({} s) and {} ({} s) must both be positive", fluid_key, dt_fluid,
                                 structure_key, dt_structure));
  const double ratio = dt_fluid / dt_structure;
  const double n = std::round(ratio);
  if (n < 1 || std::abs(ratio - n) > 1e-6 * n)
    throw InputError(fmt::format(
        "sub-cycling: {} ({:g} s) / {} ({:g} s) = {:.6g} is not a whole number; the structure takes a whole "
        "number of steps per fluid step (e.g. {} = {:g} s gives {} sub-steps)",
        fluid_key, dt_fluid, structure_key, dt_structure, ratio, structure_key, dt_fluid / std::max(1.0, std::ceil(ratio)),
        std::max(1.0, std::ceil(ratio))));
  dt_fluid_ = dt_fluid;
  substeps_ = int(n);
  dt_structure_ = dt_fluid / n;
}

void SubCycler::advance(double time, const Step& fluid, const std::function<void(double)>& between,
                        const Step& structure, const std::function<void(double)>& after) const {
  fluid(time, dt_fluid_);
  const double t_end = time + dt_fluid_;
  if (between) between(t_end);
  for (int k = 0; k < substeps_; ++k) structure(time + k * dt_structure_, dt_structure_);
  if (after) after(t_end);
}

}  // namespace mpspd::coupling
