#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "core/error.hpp"

namespace mpspd::io {

namespace {
void remove_quietly(const std::string& path) {
  std::error_code ec;
  std::filesystem::remove(path, ec);
}

// Pushes the file's data to the disk before the rename, so that after a power
// failure the new name never points at a file whose content was never written.
void sync_to_disk(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}
}  // namespace

void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw RunError("cannot create '" + tmp + "' (for '" + path + "'): " + std::strerror(errno));
    try {
      write(out);
    } catch (...) {
      out.close();
      remove_quietly(tmp);
      throw;
    }
    out.flush();
    out.close();
    // A full disk or an I/O error shows only in the stream state: never rename a partial file.
    if (out.fail()) {
      remove_quietly(tmp);
      throw RunError("writing '" + path + "' failed (disk full or I/O error)");
    }
  }
  sync_to_disk(tmp);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    remove_quietly(tmp);
    throw RunError("cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
  }
}

}  // namespace mpspd::io
