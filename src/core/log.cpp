#include "core/log.hpp"

namespace mpspd {

Log& Log::instance() {
  static Log log;
  return log;
}

void Log::open_file(const std::string& path, bool append) {
  std::lock_guard lock(mutex_);
  if (file_) std::fclose(file_);
  file_ = std::fopen(path.c_str(), append ? "a" : "w");
}

void Log::close_file() {
  std::lock_guard lock(mutex_);
  if (file_) std::fclose(file_);
  file_ = nullptr;
}

void Log::write(LogLevel level, const std::string& msg) {
  static const char* tags[] = {"debug", "info", "warning", "error"};
  std::lock_guard lock(mutex_);
  const char* tag = tags[static_cast<int>(level)];
  if (file_) {
    std::fprintf(file_, "[%s] %s\n", tag, msg.c_str());
    std::fflush(file_);
  }
  if (level >= console_level_) {
    std::FILE* out = level >= LogLevel::warn ? stderr : stdout;
    // Clear a progress line that may be showing, so the message starts at column 0.
    if (progress_active_) std::fputs("\r\033[K", stdout), std::fflush(stdout);
    if (level == LogLevel::info)
      std::fprintf(out, "%s\n", msg.c_str());
    else
      std::fprintf(out, "%s: %s\n", tag, msg.c_str());
    std::fflush(out);
  }
}

}  // namespace mpspd
