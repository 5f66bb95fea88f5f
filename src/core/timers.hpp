#pragma once
// Wall-clock time per named phase of the step (neighbour search, PPE, PD forces, ...),
// reported in summary.json and at the end of the log.
#include <chrono>
#include <map>
#include <string>

namespace mpspd {

class PhaseTimers {
 public:
  class Scope {
   public:
    Scope(PhaseTimers& t, const std::string& phase)
        : t_(t), phase_(phase), start_(std::chrono::steady_clock::now()) {}
    ~Scope() {
      t_.add(phase_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
    }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    PhaseTimers& t_;
    std::string phase_;
    std::chrono::steady_clock::time_point start_;
  };

  Scope scope(const std::string& phase) { return Scope(*this, phase); }
  void add(const std::string& phase, double seconds) { seconds_[phase] += seconds; }
  const std::map<std::string, double>& all() const { return seconds_; }
  double get(const std::string& phase) const {
    auto it = seconds_.find(phase);
    return it == seconds_.end() ? 0.0 : it->second;
  }

 private:
  std::map<std::string, double> seconds_;
};

}  // namespace mpspd
