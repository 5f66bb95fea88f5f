#pragma once
// A physics module advances one or more bodies in time: the MPS fluid with its
// walls, a PD structure, a coupled fluid-structure pair. The driver (app/simulation)
// owns the modules, calls them in case order each step, and handles everything
// that is the same for all of them through the particle sets they expose:
// output, probes, health checks and the per-particle part of checkpoints.
#include <istream>
#include <limits>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "core/particle_set.hpp"
#include "core/timers.hpp"

namespace mpspd {

/// Numbers a module reports: solver iterations, broken bonds, removed particles ...
/// Summed over a run they go to summary.json; the driver logs them at output times.
using Counters = std::map<std::string, double>;

/// Case-wide settings every module may need, read by the driver from the case's top level.
struct GlobalSettings {
  Vec3 gravity{0, 0, -9.81};
  Aabb domain;             // particles must stay inside (the run stops or removes them otherwise)
  double dt = 0;           // fixed time step (s); 0 = each step takes min(stable_dt) of the modules
  double dt_max = 0;       // upper bound on an adaptive step (0 = none)
  double cfl = 0.5;        // Courant number for adaptive steps
  double end_time = 0;     // simulated end time (s)
  int threads = 1;         // OpenMP threads in use
};

class Module {
 public:
  virtual ~Module() = default;
  virtual std::string name() const = 0;

  /// Particle sets this module owns, in the order they are written. Their fields
  /// flagged kFieldOutput go to the VTU files, kFieldCheckpoint to checkpoints.
  virtual std::vector<ParticleSet*> bodies() = 0;

  /// Called once after construction, and again after a restart has loaded the
  /// particle fields and load_state(): rebuild neighbour lists and derived data.
  virtual void initialize(double time) {}

  /// Largest step this module accepts now (CFL, PD stability); +inf if it has no limit.
  virtual double stable_dt() const { return std::numeric_limits<double>::infinity(); }

  /// Advances the module's bodies from `time` to `time + dt`. Throws RunError on failure.
  virtual void advance(double time, double dt, PhaseTimers& timers) = 0;

  /// Called after every step (and once before the first): throws RunError when the module's
  /// state shows the run went unstable in a way the driver's own checks (non-finite values,
  /// particles leaving the domain) cannot see, e.g. a fluid gaining energy it cannot have.
  virtual void check_stability(double time) {}

  /// Energy terms (J) at the current state, e.g. "fluid_kinetic". Written to energy.csv.
  virtual void energies(std::map<std::string, double>& out) const {}

  /// Counters accumulated since the start: summed into summary.json.
  virtual void counters(Counters& out) const {}

  /// Memory held besides the particle fields (neighbour lists, bonds, matrices), in bytes.
  virtual std::size_t memory_bytes() const { return 0; }

  /// A few lines describing the module's setup for `mpspd check` (spacings, model, solver).
  virtual std::vector<std::string> describe() const { return {}; }

  /// State that is not a per-particle field (bond arrays, solver history, counters).
  virtual void save_state(std::ostream& out) const {}
  virtual void load_state(std::istream& in) {}
};

}  // namespace mpspd
