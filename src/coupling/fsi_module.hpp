#pragma once
// The coupled fluid-structure module: one MPS fluid (with its walls) and the PD
// structures, coupled by PtoP or KFBI transfers (interface_map.hpp, transfer.hpp),
// advanced by Modified Serial Staggered sub-cycling (subcycling.hpp), with DEM
// contact of fragments against rigid obstacles and each other (src/contact).
// Reads `fluid:`, `structures:` and `coupling:` (docs/case-format.md).
//
// The fluid sees each structure as MPS structural particles appended to its `walls`
// set; the module owns their positions, velocities and types. See docs/coupling.md.
#include <memory>

#include "core/module.hpp"
#include "io/config.hpp"

namespace mpspd::coupling {

/// Builds the coupled module from the case's root (needs `fluid`, `structures`, `coupling`
/// and a fixed `time.dt`).
std::unique_ptr<Module> make_fsi_module(const ConfigNode& root, const GlobalSettings& g);

}  // namespace mpspd::coupling
