#pragma once
// Probes sample the state at output times into probes.csv. They are generic: they
// read the particle sets of the modules by body and field name, so any module's
// fields can be probed without code in the module.
//
// Kinds (docs/case-format.md, section probes):
//   field        - a field interpolated at a point (Shepard average, Wendland kernel)
//   displacement - a component of a field (default `displacement`) of the material
//                  point nearest to a given position at the start, followed by its id
//   height       - water height at (x, y): top of the continuous particle column
//   front        - leading edge of a body along an axis
//   sum          - total of a field (default `force`) over a body or a region of it
#include <memory>
#include <string>
#include <vector>

#include "core/particle_set.hpp"
#include "geometry/shape.hpp"
#include "io/config.hpp"

namespace mpspd {

class Probe {
 public:
  virtual ~Probe() = default;
  const std::string& name() const { return name_; }
  /// Looks up the body among `bodies` (called once all modules exist); errors name the case key.
  virtual void bind(const std::vector<ParticleSet*>& bodies) = 0;
  virtual double sample() = 0;

 protected:
  std::string name_;
};

/// Reads the `probes:` list of a case.
std::vector<std::unique_ptr<Probe>> parse_probes(const ConfigNode& list);

}  // namespace mpspd
