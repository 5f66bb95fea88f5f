#pragma once
// Files that are either completely written or not there: content goes to
// "<path>.tmp", is flushed, then renamed over <path> (rename is atomic on POSIX).
// A crash or kill during the write leaves the previous file intact.
#include <functional>
#include <ostream>
#include <string>

namespace mpspd::io {

/// Calls `write` with a binary stream on a temporary file, then renames it to `path`.
/// Throws RunError if anything fails (the temporary file is removed then).
void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace mpspd::io
