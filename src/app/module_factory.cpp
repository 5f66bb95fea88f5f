#include "app/module_factory.hpp"

#if __has_include("mps/mps_module.hpp")
#include "mps/mps_module.hpp"
#define MPSPD_HAVE_MPS 1
#endif
#if __has_include("pd/pd_module.hpp")
#include "pd/pd_module.hpp"
#define MPSPD_HAVE_PD 1
#endif

namespace mpspd {

std::vector<std::unique_ptr<Module>> build_modules(const ConfigNode& root, const GlobalSettings& global) {
  std::vector<std::unique_ptr<Module>> modules;
  if (auto fluid = root.find("fluid")) {
#ifdef MPSPD_HAVE_MPS
    modules.push_back(mps::make_mps_module(*fluid, global));
#else
    fluid->fail("this build has no MPS fluid solver");
#endif
  }
  if (auto structures = root.find("structures")) {
#ifdef MPSPD_HAVE_PD
    modules.push_back(pd::make_pd_module(*structures, global));
#else
    structures->fail("this build has no peridynamic solver");
#endif
  }
  return modules;
}

}  // namespace mpspd
