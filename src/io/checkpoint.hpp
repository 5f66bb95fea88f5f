#pragma once
// Checkpoints: one binary file with a header (magic, format version, time, step,
// the case text), every particle set's fields flagged kFieldCheckpoint (matched
// by set and field name when read back, so the reader needs no layout knowledge),
// and named blobs for module state that is not per-particle. Written atomically
// (io/atomic_file.hpp): the last good checkpoint survives a crash during writing.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/particle_set.hpp"

namespace mpspd::io {

struct CheckpointHeader {
  double time = 0;
  std::int64_t step = 0;
  double next_output_time = 0;
  std::int64_t output_index = 0;   // index of the next output file
  std::string case_text;           // the case as run (after --set), for the record
};

class CheckpointData {
 public:
  CheckpointHeader header;
  /// Copies the checkpoint fields of `set` (all particles) under the set's name.
  void add_set(const ParticleSet& set);
  /// Module state, by name.
  std::map<std::string, std::string> blobs;

  /// Restores a set saved under its name: resizes it and fills every checkpoint field
  /// present in both (throws RunError if the set or a registered checkpoint field is missing).
  void restore_set(ParticleSet& set) const;

  void write(const std::string& path) const;  // atomic
  static CheckpointData read(const std::string& path);  // throws InputError if missing or corrupt

 private:
  struct SavedSet {
    std::uint64_t n = 0;
    std::int32_t next_id = 0;
    std::map<std::string, std::vector<std::vector<double>>> reals;
    std::map<std::string, std::vector<std::int32_t>> ints;
  };
  std::map<std::string, SavedSet> sets_;
};

}  // namespace mpspd::io
