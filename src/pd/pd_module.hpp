#pragma once
// The PD structures of a case as one driver module (keys: docs/case-format.md,
// section "PD structure"). Each entry of `structures:` becomes one body, a
// ParticleSet named by the entry's `name`; all bodies step together.
#include <memory>

#include "core/module.hpp"
#include "io/config.hpp"
#include "pd/pd_solver.hpp"

namespace mpspd::pd {

std::unique_ptr<Module> make_pd_module(const ConfigNode& structures, const GlobalSettings& g);

/// Builds one body from its case entry (also used by couplings that own their structure).
Body parse_structure(const ConfigNode& node, const GlobalSettings& g, double& time_step);

}  // namespace mpspd::pd
