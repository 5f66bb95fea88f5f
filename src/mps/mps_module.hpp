#pragma once
// The MPS fluid as a Module: reads the case's `fluid:` section, builds the fluid and
// wall particles, and exposes them as the bodies `fluid` and `walls`.
#include <memory>

#include "core/module.hpp"
#include "io/config.hpp"
#include "mps/mps_solver.hpp"

namespace mpspd::mps {

/// Reads the solver parameters (everything but the geometry) from a `fluid:` section.
MpsParams read_mps_params(const ConfigNode& fluid, const GlobalSettings& g);

/// Builds the solver with its particles from a `fluid:` section.
std::unique_ptr<MpsSolver> build_mps_solver(const ConfigNode& fluid, const GlobalSettings& g);

std::unique_ptr<Module> make_mps_module(const ConfigNode& fluid, const GlobalSettings& g);

}  // namespace mpspd::mps
