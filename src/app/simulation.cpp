#include "app/simulation.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/module_factory.hpp"
#include "app/signals.hpp"
#include "app/version.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "io/atomic_file.hpp"
#include "io/json_writer.hpp"

namespace fs = std::filesystem;

namespace mpspd {

namespace {
std::string fmt_bytes(double b) {
  if (b > 1e9) return fmt::format("{:.2f} GB", b / 1e9);
  if (b > 1e6) return fmt::format("{:.1f} MB", b / 1e6);
  return fmt::format("{:.0f} kB", b / 1e3);
}
// The next point of a schedule t = k * interval strictly after `time`.
double next_after(double time, double interval) {
  return (std::floor(time / interval + 1e-9) + 1) * interval;
}
}  // namespace

Simulation::Simulation(const RunOptions& options, const ModuleBuilder& builder) : options_(options) {
  if (options_.threads < 0) throw InputError("-j: the number of threads must be positive");
  if (options_.threads > 0) omp_set_num_threads(options_.threads);
  case_ = CaseFile::load(options_.case_path, options_.overrides);
  const ConfigNode root = case_->root();
  settings_ = read_case_settings(root);
  if (!options_.out_dir.empty()) settings_.output.dir = options_.out_dir;
  settings_.global.threads = omp_get_max_threads();

  modules_ = builder ? builder(root, settings_.global) : build_modules(root, settings_.global);
  if (auto p = root.find("probes")) probes_ = parse_probes(*p);
  case_->check_unused();
  if (modules_.empty())
    throw InputError(case_->file_name() + ": the case has nothing to simulate: give a 'fluid' section, 'structures', or both");

  for (auto& m : modules_) m->initialize(0.0);
  const auto all = bodies();
  for (auto& p : probes_) p->bind(all);
}

Simulation::~Simulation() = default;

std::vector<ParticleSet*> Simulation::bodies() const {
  std::vector<ParticleSet*> out;
  for (const auto& m : modules_)
    for (ParticleSet* b : m->bodies()) out.push_back(b);
  return out;
}

double Simulation::choose_dt() const {
  if (settings_.global.dt > 0) return settings_.global.dt;
  double dt = std::numeric_limits<double>::infinity();
  for (const auto& m : modules_) dt = std::min(dt, m->stable_dt());
  if (settings_.global.dt_max > 0) dt = std::min(dt, settings_.global.dt_max);
  if (!std::isfinite(dt))
    throw InputError(case_->file_name() + ": key 'time.dt': no module limits the step; give a fixed time.dt");
  return dt;
}

std::string Simulation::describe() const {
  std::string s;
  s += fmt::format("case      {} ({})\n", settings_.name, case_->file_name());
  if (!settings_.description.empty()) s += fmt::format("          {}\n", settings_.description);
  const Aabb& d = settings_.global.domain;
  s += fmt::format("domain    [{}, {}, {}] - [{}, {}, {}] m\n", d.lo.x, d.lo.y, d.lo.z, d.hi.x, d.hi.y, d.hi.z);
  s += fmt::format("gravity   [{}, {}, {}] m/s2\n", settings_.global.gravity.x, settings_.global.gravity.y,
                   settings_.global.gravity.z);
  s += "bodies\n";
  std::size_t field_bytes = 0, module_bytes = 0, total_particles = 0;
  for (ParticleSet* b : bodies()) {
    s += fmt::format("  {:<16} {:>10} particles  spacing {:g} m\n", b->name(), b->owned(), b->spacing());
    field_bytes += b->memory_bytes();
    total_particles += b->owned();
  }
  s += "modules\n";
  for (const auto& m : modules_) {
    s += fmt::format("  {}\n", m->name());
    for (const auto& line : m->describe()) s += fmt::format("    {}\n", line);
    module_bytes += m->memory_bytes();
  }
  const double end = settings_.global.end_time;
  const double dt = choose_dt();
  if (settings_.global.dt > 0)
    s += fmt::format("time      end {:g} s, fixed dt {:g} s: {} steps\n", end, dt, std::llround(std::ceil(end / dt - 1e-9)));
  else
    s += fmt::format("time      end {:g} s, adaptive dt (CFL {:g}), first dt {:.3e} s: about {:.0f} steps or more\n", end,
                     settings_.global.cfl, dt, std::ceil(end / dt));
  const auto& o = settings_.output;
  s += fmt::format("output    {} frames every {:g} s into {}/\n", std::llround(std::floor(end / o.interval + 1e-9)) + 1,
                   o.interval, o.dir);
  std::string names;
  for (const auto& p : probes_) names += (names.empty() ? "" : ", ") + p->name();
  s += fmt::format("probes    every {:g} s: {}\n", o.probe_interval, names.empty() ? "(none)" : names);
  s += o.checkpoint_interval > 0 ? fmt::format("checkpoint every {:g} s and at the end\n", o.checkpoint_interval)
                                 : std::string("checkpoint at the end and on interrupt\n");
  s += fmt::format("memory    about {} ({} particles: fields {}, solver data {})\n", fmt_bytes(field_bytes + module_bytes),
                   total_particles, fmt_bytes(field_bytes), fmt_bytes(module_bytes));
  s += fmt::format("threads   {}\n", settings_.global.threads);
  return s;
}

void Simulation::open_outputs(bool restarting) {
  const std::string& dir = settings_.output.dir;
  fs::create_directories(fs::path(dir) / "vtu");
  pvd_.clear();
  for (ParticleSet* b : bodies()) {
    pvd_.emplace_back((fs::path(dir) / (b->name() + ".pvd")).string());
    if (restarting) {
      pvd_.back().load_existing();
      pvd_.back().truncate_after(time_);
    }
  }
  std::vector<std::string> cols{"time"};
  for (const auto& p : probes_) cols.push_back(p->name());
  probes_csv_.open((fs::path(dir) / "probes.csv").string(), cols, restarting, time_);
  std::map<std::string, double> e;
  for (const auto& m : modules_) m->energies(e);
  energy_names_.clear();
  std::vector<std::string> ecols{"time"};
  for (const auto& [k, v] : e) energy_names_.push_back(k), ecols.push_back(k);
  energy_csv_.open((fs::path(dir) / "energy.csv").string(), ecols, restarting, time_);
}

void Simulation::write_frame() {
  auto scope = timers_.scope("output");
  const auto all = bodies();
  for (std::size_t k = 0; k < all.size(); ++k) {
    const std::string file = fmt::format("vtu/{}_{:06d}.vtu", all[k]->name(), frame_index_);
    io::write_vtu((fs::path(settings_.output.dir) / file).string(), *all[k], time_);
    pvd_[k].add(time_, file);
  }
  ++frame_index_;
}

void Simulation::sample() {
  auto scope = timers_.scope("probes");
  std::vector<double> row{time_};
  for (auto& p : probes_) row.push_back(p->sample());
  probes_csv_.row(row);
  std::map<std::string, double> e;
  for (const auto& m : modules_) m->energies(e);
  std::vector<double> erow{time_};
  for (const auto& k : energy_names_) erow.push_back(e.count(k) ? e[k] : 0.0);
  energy_csv_.row(erow);
}

void Simulation::check_health(bool all_fields) const {
  const Aabb& dom = settings_.global.domain;
  for (ParticleSet* b : bodies()) {
    const std::size_t n = b->owned();
    const double *x = b->x(), *y = b->y(), *z = b->z();
    std::size_t bad = n;
#pragma omp parallel for reduction(min : bad)
    for (std::size_t i = 0; i < n; ++i)
      if (!(x[i] >= dom.lo.x && x[i] <= dom.hi.x && y[i] >= dom.lo.y && y[i] <= dom.hi.y && z[i] >= dom.lo.z &&
            z[i] <= dom.hi.z))
        bad = std::min(bad, i);
    if (bad < n) {
      const Vec3 p = b->position(bad);
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
        throw RunError(fmt::format("body '{}': particle {} left the domain at t = {:.6g} s (position [{:.4g}, {:.4g}, {:.4g}])",
                                   b->name(), b->id()[bad], time_, p.x, p.y, p.z));
      throw RunError(fmt::format("body '{}': particle {} has a non-finite position at t = {:.6g} s (the run went unstable)",
                                 b->name(), b->id()[bad], time_));
    }
    if (!all_fields) continue;
    for (int f = 0; f < b->real_count(); ++f) {
      const auto& field = b->real_field(f);
      for (int c = 0; c < field.ncomp; ++c) {
        const double* v = field.comp[c].data();
        std::size_t first = n;
#pragma omp parallel for reduction(min : first)
        for (std::size_t i = 0; i < n; ++i)
          if (!std::isfinite(v[i])) first = std::min(first, i);
        if (first < n)
          throw RunError(fmt::format("body '{}': field '{}' is {} at particle {} at t = {:.6g} s (the run went unstable)",
                                     b->name(), field.name, v[first], b->id()[first], time_));
      }
    }
  }
}

io::CheckpointData Simulation::snapshot() const {
  io::CheckpointData d;
  d.header.time = time_;
  d.header.step = step_;
  d.header.next_output_time = next_frame_;
  d.header.output_index = frame_index_;
  d.header.case_text = case_->dump();
  for (ParticleSet* b : bodies()) d.add_set(*b);
  for (std::size_t k = 0; k < modules_.size(); ++k) {
    std::ostringstream os(std::ios::binary);
    modules_[k]->save_state(os);
    d.blobs[fmt::format("module{}:{}", k, modules_[k]->name())] = os.str();
  }
  return d;
}

void Simulation::restore(const io::CheckpointData& d) {
  for (ParticleSet* b : bodies()) d.restore_set(*b);
  for (std::size_t k = 0; k < modules_.size(); ++k) {
    const std::string key = fmt::format("module{}:{}", k, modules_[k]->name());
    auto it = d.blobs.find(key);
    if (it == d.blobs.end()) throw InputError("checkpoint has no state for module '" + modules_[k]->name() + "'");
    std::istringstream is(it->second, std::ios::binary);
    modules_[k]->load_state(is);
  }
  time_ = d.header.time;
  step_ = d.header.step;
  next_frame_ = d.header.next_output_time;
  frame_index_ = d.header.output_index;
  for (auto& m : modules_) m->initialize(time_);
}

void Simulation::write_checkpoint(const std::string& path) const {
  auto t0 = std::chrono::steady_clock::now();
  snapshot().write(path);
  log_info("checkpoint at t = {:.6g} s written to {} ({:.2f} s)", time_, path,
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

void Simulation::write_summary(RunStatus status, double wall) const {
  io::Json j;
  j["name"] = settings_.name;
  j["case_file"] = case_->file_name();
  j["version"] = version();
  j["status"] = status == RunStatus::completed ? "completed" : status == RunStatus::interrupted ? "interrupted" : "failed";
  j["message"] = message_;
  j["threads"] = settings_.global.threads;
  io::Json& b = j["bodies"];
  std::size_t total = 0;
  for (ParticleSet* body : bodies()) {
    io::Json& e = b[body->name()];
    e["particles"] = body->owned();
    e["spacing"] = body->spacing();
    total += body->owned();
  }
  j["particles"] = total;
  j["steps"] = step_;
  j["simulated_time"] = time_;
  j["end_time"] = settings_.global.end_time;
  j["last_dt"] = last_dt_;
  j["frames"] = frame_index_;
  j["wall_time_s"] = wall;
  j["steps_per_second"] = wall > 0 ? double(step_) / wall : 0.0;
  io::Json& ph = j["phases_s"];
  for (const auto& [k, v] : timers_.all()) ph[k] = v;
  io::Json& c = j["counters"];
  for (const auto& m : modules_) {
    Counters cs;
    m->counters(cs);
    for (const auto& [k, v] : cs) c[k] = v;
  }
  const std::string text = j.dump();
  io::write_file_atomic((fs::path(settings_.output.dir) / "summary.json").string(),
                        [&](std::ostream& os) { os << text << "\n"; });
}

RunStatus Simulation::run() {
  const std::string& dir = settings_.output.dir;
  const bool restarting = !options_.restart.empty();
  fs::create_directories(dir);
  Log::instance().open_file((fs::path(dir) / "mpspd.log").string(), restarting);
  Log::instance().set_console_level(options_.quiet ? LogLevel::warn : LogLevel::info);
  const auto wall0 = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(); };
  log_info("mpspd {} - case {} ({}), {} threads", version(), settings_.name, case_->file_name(), settings_.global.threads);

  if (restarting) {
    const auto data = io::CheckpointData::read(options_.restart);
    if (data.header.case_text != case_->dump())
      log_warn("the case differs from the one the checkpoint was written with (fine for a changed end time)");
    restore(data);
    log_info("restarted from {} at t = {:.6g} s, step {}", options_.restart, time_, step_);
  } else {
    io::write_file_atomic((fs::path(dir) / "case.yaml").string(), [&](std::ostream& os) { os << case_->dump() << "\n"; });
  }
  open_outputs(restarting);
  const auto& out = settings_.output;
  next_sample_ = restarting ? next_after(time_, out.probe_interval) : 0.0;
  // A restart with a shorter `output.interval` (e.g. dense frames just before a blow-up) starts
  // that schedule at once instead of after the frame the checkpoint had planned.
  if (restarting) next_frame_ = std::min(next_frame_, next_after(time_, out.interval));
  next_checkpoint_ = out.checkpoint_interval > 0 ? next_after(time_, out.checkpoint_interval) : 0.0;
  const std::string checkpoint_path = (fs::path(dir) / "checkpoint.chk").string();

  RunStatus status = RunStatus::completed;
  reset_stop_request();
  install_stop_handlers();
  try {
    check_health(true);
    for (auto& m : modules_) m->check_stability(time_);  // arms the energy guards
    if (!restarting) {
      sample();
      next_sample_ = out.probe_interval;
      write_frame();
      next_frame_ = out.interval;
    }
    last_good_ = std::make_unique<io::CheckpointData>(snapshot());
    progress_.start(time_, settings_.global.end_time, step_, !options_.quiet);
    const double end = settings_.global.end_time;
    while (time_ < end * (1 - 1e-12)) {
      if (stop_requested()) {
        progress_.finish();
        message_ = fmt::format("interrupted by signal {} at t = {:.6g} s", stop_signal(), time_);
        log_warn("{}", message_);
        write_checkpoint(checkpoint_path);
        status = RunStatus::interrupted;
        break;
      }
      double dt = choose_dt();
      // Land on the end time instead of overshooting it by most of a step, in two equal steps
      // rather than a full one and a sliver: the MPS source term (n* - n0)/dt^2 of a sliver step
      // turns round-off-level density errors into pressures of 10^5 Pa (seen at the last step
      // of the still tank, 1e-6 s after a CFL step).
      if (settings_.global.dt == 0) {
        const double remaining = end - time_;
        if (dt >= remaining * (1 - 1e-12)) dt = remaining;
        else if (2 * dt > remaining) dt = remaining / 2;
      }
      for (auto& m : modules_) m->advance(time_, dt, timers_);
      time_ += dt;
      ++step_;
      last_dt_ = dt;
      const double eps = 1e-9 * dt;
      const bool frame_due = time_ >= next_frame_ - eps || time_ >= end * (1 - 1e-12);
      {
        auto scope = timers_.scope("health");
        check_health(frame_due);
        for (auto& m : modules_) m->check_stability(time_);
      }
      if (time_ >= next_sample_ - eps) {
        sample();
        next_sample_ = next_after(time_ + eps, out.probe_interval);
      }
      if (frame_due) {
        write_frame();
        next_frame_ = next_after(time_ + eps, out.interval);
        *last_good_ = snapshot();
      }
      if (next_checkpoint_ > 0 && time_ >= next_checkpoint_ - eps) {
        write_checkpoint(checkpoint_path);
        next_checkpoint_ = next_after(time_ + eps, out.checkpoint_interval);
      }
      progress_.update(time_, step_, dt);
    }
    progress_.update(time_, step_, last_dt_, true);
    progress_.finish();
    if (status == RunStatus::completed) {
      write_checkpoint(checkpoint_path);
      message_ = fmt::format("completed: t = {:.6g} s in {} steps, {:.1f} s wall time", time_, step_, wall());
    }
  } catch (const std::exception& e) {
    progress_.finish();
    status = RunStatus::failed;
    message_ = e.what();
    log_error("{}", message_);
    if (last_good_) {
      const std::string p = (fs::path(dir) / "last_good.chk").string();
      try {
        last_good_->write(p);
        log_error("the last good state (t = {:.6g} s, also the last VTU frame) is in {}", last_good_->header.time, p);
      } catch (const std::exception& e2) {
        log_error("could not write the last good state: {}", e2.what());
      }
    }
  }
  probes_csv_.close();
  energy_csv_.close();
  for (const auto& [k, v] : timers_.all()) log_info("  phase {:<24} {:10.3f} s", k, v);
  try {
    write_summary(status, wall());
  } catch (const std::exception& e) {
    log_error("could not write summary.json: {}", e.what());
  }
  if (status == RunStatus::completed) log_info("{}", message_);
  log_info("results in {}/ - open {}/*.pvd in ParaView", dir, dir);
  return status;
}

}  // namespace mpspd
