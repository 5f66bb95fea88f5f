#pragma once
// One logger for the whole program: messages go to the run's log file always,
// and to the terminal unless they are debug-level. Thread-safe.
#include <fmt/format.h>

#include <cstdio>
#include <mutex>
#include <string>

namespace mpspd {

enum class LogLevel { debug, info, warn, error };

class Log {
 public:
  static Log& instance();
  void open_file(const std::string& path, bool append = false);
  void close_file();
  void set_console_level(LogLevel l) { console_level_ = l; }
  void write(LogLevel level, const std::string& msg);
  /// Called by the progress line so that a message does not land on top of it.
  void set_progress_active(bool a) { progress_active_ = a; }

 private:
  std::mutex mutex_;
  std::FILE* file_ = nullptr;
  LogLevel console_level_ = LogLevel::info;
  bool progress_active_ = false;
};

template <typename... Args>
void log_info(fmt::format_string<Args...> f, Args&&... args) {
  Log::instance().write(LogLevel::info, fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void log_warn(fmt::format_string<Args...> f, Args&&... args) {
  Log::instance().write(LogLevel::warn, fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void log_error(fmt::format_string<Args...> f, Args&&... args) {
  Log::instance().write(LogLevel::error, fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void log_debug(fmt::format_string<Args...> f, Args&&... args) {
  Log::instance().write(LogLevel::debug, fmt::format(f, std::forward<Args>(args)...));
}

}  // namespace mpspd
