#include "app/cli.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <iostream>

#include "app/simulation.hpp"
#include "app/version.hpp"
#include "core/error.hpp"
#include "core/log.hpp"

namespace mpspd {

int run_cli(int argc, char** argv) {
  CLI::App app{"mpspd: 3D fluid-structure interaction with fracture (MPS fluid + peridynamic structures)", "mpspd"};
  app.set_version_flag("--version", std::string("mpspd ") + version());
  app.require_subcommand(1);
  app.footer(
      "Exit status: 0 success, 1 bad input (case file or command line), 2 the run failed (unstable, solver "
      "breakdown; the last good state is kept), 130 interrupted (a checkpoint was written).\n"
      "Documentation: docs/cli.md, docs/case-format.md.");

  RunOptions opt;
  CLI::App* run = app.add_subcommand("run", "run a case");
  run->add_option("case", opt.case_path, "case file (YAML)")->required();
  run->add_option("-o,--output", opt.out_dir, "output folder (default: output.dir of the case, else runs/<name>)");
  run->add_option("-j,--threads", opt.threads, "OpenMP threads (default: all cores)");
  run->add_option("--set", opt.overrides, "override a case key: key.path=value (repeatable), e.g. --set fluid.spacing=0.02")
      ->take_all();
  run->add_option("--restart", opt.restart, "continue from a checkpoint file");
  run->add_flag("-q,--quiet", opt.quiet, "no progress line; only warnings and errors on the terminal");

  RunOptions copt;
  CLI::App* check = app.add_subcommand("check", "validate a case and print what it would run; writes nothing");
  check->add_option("case", copt.case_path, "case file (YAML)")->required();
  check->add_option("--set", copt.overrides, "override a case key: key.path=value (repeatable)")->take_all();
  check->add_option("-j,--threads", copt.threads, "OpenMP threads");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }

  try {
    if (check->parsed()) {
      Simulation sim(copt);
      std::cout << sim.describe() << "case is valid\n";
      return kExitOk;
    }
    Simulation sim(opt);
    switch (sim.run()) {
      case RunStatus::completed: return kExitOk;
      case RunStatus::interrupted: return kExitInterrupted;
      case RunStatus::failed: return kExitRunFailed;
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitRunFailed;
  }
  return kExitOk;
}

}  // namespace mpspd
