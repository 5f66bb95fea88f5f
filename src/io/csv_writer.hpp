#pragma once
// Time series as CSV (probes.csv, energy.csv): a header row of column names, then
// one row per output time, numbers with full precision, flushed per row so the
// file can be plotted while the run goes on.
#include <cstdio>
#include <string>
#include <vector>

namespace mpspd::io {

class CsvWriter {
 public:
  CsvWriter() = default;
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  /// Creates the file with the header. With `append`, keeps an existing file's rows
  /// up to time `keep_until` (first column) - used when a run restarts.
  void open(const std::string& path, const std::vector<std::string>& columns, bool append = false,
            double keep_until = 0);
  void row(const std::vector<double>& values);
  void close();
  bool is_open() const { return file_ != nullptr; }

 private:
  std::FILE* file_ = nullptr;
  std::size_t ncol_ = 0;
  std::string path_;
};

}  // namespace mpspd::io
