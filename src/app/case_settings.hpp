#pragma once
// The case's top-level keys that belong to the driver rather than to a module:
// name, domain, gravity, time stepping and the output plan.
#include <string>

#include "core/module.hpp"
#include "io/config.hpp"

namespace mpspd {

struct OutputPlan {
  std::string dir;                 // output folder
  double interval = 0;             // VTU output interval (s)
  double probe_interval = 0;       // probes.csv / energy.csv interval (s)
  double checkpoint_interval = 0;  // 0 = only at the end and on a signal
  int progress_every = 0;          // not read from the case: set by the CLI
};

struct CaseSettings {
  std::string name;
  std::string description;
  GlobalSettings global;
  OutputPlan output;
};

/// Reads the driver's keys from the case root (the module sections are read elsewhere).
CaseSettings read_case_settings(const ConfigNode& root);

}  // namespace mpspd
