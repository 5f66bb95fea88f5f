#pragma once
// Builds the physics modules a case asks for from its sections:
//   fluid                    -> MPS fluid with its walls
//   structures               -> peridynamic bodies
//   fluid + structures + coupling -> one coupled MPS-PD module
#include <memory>
#include <vector>

#include "core/module.hpp"
#include "io/config.hpp"

namespace mpspd {

std::vector<std::unique_ptr<Module>> build_modules(const ConfigNode& root, const GlobalSettings& global);

}  // namespace mpspd
