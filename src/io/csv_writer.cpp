#include "io/csv_writer.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "core/error.hpp"
#include "core/log.hpp"
#include "io/atomic_file.hpp"

namespace mpspd::io {

namespace {
std::string header_line(const std::vector<std::string>& columns) {
  std::string h;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i) h += ',';
    h += columns[i];
  }
  return h;
}

// The rows of an existing file whose first value is <= keep_until, in file order.
// A last line without its newline (a run killed mid-write) or with no readable
// time is dropped.
std::vector<std::string> rows_to_keep(std::istream& in, double keep_until) {
  std::vector<std::string> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no newline after it: incomplete
    const char* s = line.c_str();
    char* end = nullptr;
    const double t = std::strtod(s, &end);
    if (end == s || (*end != ',' && *end != '\0')) continue;
    if (t <= keep_until) rows.push_back(line);
  }
  return rows;
}
}  // namespace

CsvWriter::~CsvWriter() {
  if (file_) std::fclose(file_);
}

void CsvWriter::open(const std::string& path, const std::vector<std::string>& columns, bool append,
                     double keep_until) {
  close();
  ncol_ = columns.size();
  const std::string header = header_line(columns);
  std::vector<std::string> kept;
  if (append && std::filesystem::exists(path)) {
    std::ifstream in(path, std::ios::binary);
    std::string old_header;
    std::getline(in, old_header);
    if (old_header == header) {
      kept = rows_to_keep(in, keep_until);
    } else {
      // The columns changed (probes edited between the runs): old rows do not fit the new header.
      const std::string moved = path + ".before-restart";
      in.close();
      std::error_code ec;
      std::filesystem::rename(path, moved, ec);
      log_warn("{}: columns differ from the restarted run's; old file moved to {}", path, moved);
    }
  }
  // Rewrite the kept part atomically, so a crash here still leaves the old file.
  write_file_atomic(path, [&](std::ostream& out) {
    out << header << '\n';
    for (const auto& r : kept) out << r << '\n';
  });
  file_ = std::fopen(path.c_str(), "ab");
  if (!file_) throw RunError("cannot open '" + path + "' for writing: " + std::strerror(errno));
  path_ = path;
}

void CsvWriter::row(const std::vector<double>& values) {
  if (!file_) throw std::logic_error("CsvWriter::row on a closed file");
  if (values.size() != ncol_)
    throw std::logic_error(fmt::format("CsvWriter: row of {} values for {} columns in {}", values.size(), ncol_, path_));
  fmt::memory_buffer buf;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) buf.push_back(',');
    fmt::format_to(std::back_inserter(buf), "{}", values[i]);  // shortest exact text
  }
  buf.push_back('\n');
  if (std::fwrite(buf.data(), 1, buf.size(), file_) != buf.size() || std::fflush(file_) != 0)
    throw RunError("writing '" + path_ + "' failed: " + std::strerror(errno));
}

void CsvWriter::close() {
  if (!file_) return;
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok) throw RunError("closing '" + path_ + "' failed: " + std::strerror(errno));
}

}  // namespace mpspd::io
