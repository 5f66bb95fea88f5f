#pragma once
// The driver: reads a case, builds its modules and probes, and runs the time loop
// with output, probes, energy, health checks, checkpoints and the summary.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "app/case_settings.hpp"
#include "app/probes.hpp"
#include "app/progress.hpp"
#include "core/module.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"
#include "io/csv_writer.hpp"
#include "io/vtu_writer.hpp"

namespace mpspd {

struct RunOptions {
  std::string case_path;
  std::string out_dir;                 // overrides output.dir when non-empty
  int threads = 0;                     // 0 = OpenMP default
  std::vector<std::string> overrides;  // --set key.path=value
  std::string restart;                 // checkpoint to continue from
  bool quiet = false;
};

enum class RunStatus { completed, interrupted, failed };

/// Makes the modules of a case; the default reads the case's sections (app/module_factory).
/// Tests pass their own to drive the loop with a module of known behaviour.
using ModuleBuilder =
    std::function<std::vector<std::unique_ptr<Module>>(const ConfigNode& root, const GlobalSettings& global)>;

class Simulation {
 public:
  /// Reads and validates the case and builds everything; throws InputError on bad input.
  explicit Simulation(const RunOptions& options, const ModuleBuilder& builder = {});
  ~Simulation();

  /// What `mpspd check` prints: bodies, spacings, steps, output plan, memory.
  std::string describe() const;
  /// Runs to the end time (or until stopped); never throws for a failed run: the
  /// status and message say what happened, and the last good state is on disk.
  RunStatus run();
  const std::string& message() const { return message_; }
  const std::string& output_dir() const { return settings_.output.dir; }
  const CaseSettings& settings() const { return settings_; }
  std::vector<ParticleSet*> bodies() const;

 private:
  double choose_dt() const;
  void open_outputs(bool restarting);
  void write_frame();
  void sample();
  void check_health(bool all_fields) const;
  io::CheckpointData snapshot() const;
  void restore(const io::CheckpointData& data);
  void write_checkpoint(const std::string& path) const;
  void write_summary(RunStatus status, double wall) const;

  RunOptions options_;
  std::shared_ptr<CaseFile> case_;
  CaseSettings settings_;
  std::vector<std::unique_ptr<Module>> modules_;
  std::vector<std::unique_ptr<Probe>> probes_;
  std::vector<std::string> energy_names_;

  double time_ = 0;
  std::int64_t step_ = 0;
  double next_frame_ = 0, next_sample_ = 0, next_checkpoint_ = 0;
  std::int64_t frame_index_ = 0;
  double last_dt_ = 0;

  std::vector<io::PvdSeries> pvd_;
  io::CsvWriter probes_csv_, energy_csv_;
  PhaseTimers timers_;
  Progress progress_;
  std::string message_;
  std::unique_ptr<io::CheckpointData> last_good_;
};

}  // namespace mpspd
