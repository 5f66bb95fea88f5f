#pragma once
// Modified Serial Staggered sub-cycling (Sun et al. 2021; paper section 2.3): each
// coupled step is one fluid step of dt_fluid, then dt_fluid / dt_structure structure
// steps under the fluid force of that fluid step. The ratio must be an integer, so
// that both solvers reach the same time at the end of each coupled step.
#include <functional>
#include <string>

namespace mpspd::coupling {

class SubCycler {
 public:
  using Step = std::function<void(double time, double dt)>;

  /// Throws InputError naming both keys if dt_fluid / dt_structure is not an integer
  /// (relative tolerance 1e-6) or either step is not positive.
  SubCycler(double dt_fluid, double dt_structure, const std::string& fluid_key = "fluid time step",
            const std::string& structure_key = "structure time step");

  int substeps() const { return substeps_; }
  double fluid_dt() const { return dt_fluid_; }
  /// The structure's step, dt_fluid / substeps exactly (so the sub-steps end on the fluid's time).
  double structure_dt() const { return dt_structure_; }

  /// One coupled step from `time`: fluid(time, dt_fluid); then between(time + dt_fluid) (the
  /// fluid-to-structure transfer; may be empty); then structure(time + k dt_s, dt_s) for
  /// k = 0 .. substeps-1; then after(time + dt_fluid) (structure-to-fluid transfer; may be empty).
  void advance(double time, const Step& fluid, const std::function<void(double)>& between, const Step& structure,
               const std::function<void(double)>& after) const;

 private:
  double dt_fluid_, dt_structure_;
  int substeps_;
};

}  // namespace mpspd::coupling
