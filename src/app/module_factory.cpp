#include "app/module_factory.hpp"

#include "coupling/fsi_module.hpp"
#include "mps/mps_module.hpp"
#include "pd/pd_module.hpp"

namespace mpspd {

std::vector<std::unique_ptr<Module>> build_modules(const ConfigNode& root, const GlobalSettings& global) {
  std::vector<std::unique_ptr<Module>> modules;
  if (root.has("coupling")) {
    // One module owns both solvers: the coupling decides the order of their steps.
    if (!root.has("fluid") || !root.has("structures"))
      root.fail_key("coupling", "a coupled case needs both a 'fluid' section and 'structures'");
    modules.push_back(coupling::make_fsi_module(root, global));
    return modules;
  }
  if (auto fluid = root.find("fluid")) modules.push_back(mps::make_mps_module(*fluid, global));
  if (auto structures = root.find("structures")) modules.push_back(pd::make_pd_module(*structures, global));
  return modules;
}

}  // namespace mpspd
