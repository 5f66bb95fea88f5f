#pragma once
// ParaView output: one VTU file (UnstructuredGrid of vertex cells, binary data in
// an appended raw section) per body and output time, and a PVD file per body that
// lists the series so ParaView opens it as one time-dependent dataset.
#include <string>
#include <vector>

#include "core/particle_set.hpp"

namespace mpspd::io {

/// Writes the owned particles of `set`: positions as points, every field flagged
/// kFieldOutput as point data (Float64 scalars or 3-component vectors, Int32 ints),
/// and the time as field data "TimeValue". Written to a temporary file and renamed.
void write_vtu(const std::string& path, const ParticleSet& set, double time);

/// A .pvd collection file. add() appends an entry and rewrites the file at once
/// (atomically), so the series is usable while the run goes on and after a crash.
class PvdSeries {
 public:
  PvdSeries() = default;
  explicit PvdSeries(std::string path) : path_(std::move(path)) {}
  /// `file` is the VTU path relative to the PVD's folder.
  void add(double time, const std::string& file);
  /// Drops entries later than `time` (a restarted run rewrites them).
  void truncate_after(double time);
  /// Reads an existing PVD (written by this class) to continue its series after a restart.
  void load_existing();
  const std::string& path() const { return path_; }
  std::size_t size() const { return entries_.size(); }

 private:
  void write() const;
  std::string path_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace mpspd::io
