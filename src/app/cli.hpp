#pragma once
// The command line: `mpspd run`, `mpspd check`, --help, --version.
// Exit status: 0 success, 1 bad input, 2 failed run, 130 interrupted (checkpoint written).
namespace mpspd {

enum ExitCode { kExitOk = 0, kExitBadInput = 1, kExitRunFailed = 2, kExitInterrupted = 130 };

int run_cli(int argc, char** argv);

}  // namespace mpspd
