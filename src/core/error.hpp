#pragma once
// Error kinds map onto the program's exit status (docs/cli.md): bad input is 1,
// a run that fails (instability, solver breakdown, I/O failure) is 2.
#include <stdexcept>
#include <string>

namespace mpspd {

/// The user's input is wrong: case file, command-line value, missing file.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The run itself failed: NaN, a particle leaving the domain, a solver that diverged.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace mpspd
