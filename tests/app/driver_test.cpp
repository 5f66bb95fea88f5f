// The driver's own behaviour, with a module of known dynamics (particles on springs
// towards their start positions, velocity Verlet): restart gives the same result as
// an uninterrupted run, instabilities stop the run and keep the last good state,
// probes and output land where the case says.
#include <gtest/gtest.h>

#include <csignal>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/simulation.hpp"
#include "core/error.hpp"
#include "io/checkpoint.hpp"

using namespace mpspd;
namespace fs = std::filesystem;

namespace {

class SpringModule : public Module {
 public:
  SpringModule(const ConfigNode& node, const GlobalSettings& g) : set_("springs") {
    k_ = node.positive("stiffness");
    blow_up_at_ = node.get<double>("blow_up_at", -1.0);
    interrupt_at_call_ = node.get<long>("interrupt_at_call", -1);
    const int n = node.get<int>("count");
    set_.set_spacing(0.1);
    set_.resize(n);
    vel_ = set_.add_real("velocity", 3);
    x0_ = set_.add_real("initial_position", 3, kFieldCheckpoint);
    for (int i = 0; i < n; ++i) {
      const Vec3 p{0.1 * i + 0.05, 0.5, 0.5};
      set_.set_position(i, p);
      for (int c = 0; c < 3; ++c) set_.real(x0_, c)[i] = p[c];
      set_.real(vel_, 0)[i] = 0.01 * std::sin(i + 1.0);
      set_.real(vel_, 2)[i] = 0.02 * std::cos(i + 1.0);
    }
  }
  std::string name() const override { return "springs"; }
  std::vector<ParticleSet*> bodies() override { return {&set_}; }
  double stable_dt() const override { return 0.1 / std::sqrt(k_) * (1 + 0.1 * std::sin(calls_)); }
  void advance(double t, double dt, PhaseTimers& timers) override {
    auto scope = timers.scope("springs");
    ++calls_;
    const std::size_t n = set_.owned();
    double* pos[3] = {set_.x(), set_.y(), set_.z()};
    for (int c = 0; c < 3; ++c) {
      double* v = set_.real(vel_, c);
      const double* x0 = set_.real(x0_, c);
      for (std::size_t i = 0; i < n; ++i) {
        v[i] += -k_ * (pos[c][i] - x0[i]) * dt;
        pos[c][i] += v[i] * dt;
      }
    }
    if (blow_up_at_ >= 0 && t + dt > blow_up_at_) set_.real(vel_, 1)[3] = std::nan("");
    if (calls_ == interrupt_at_call_) std::raise(SIGINT);  // as if the user pressed Ctrl-C
  }
  void energies(std::map<std::string, double>& out) const override {
    double e = 0;
    for (int c = 0; c < 3; ++c)
      for (std::size_t i = 0; i < set_.owned(); ++i) e += 0.5 * std::pow(set_.real(vel_, c)[i], 2);
    out["kinetic"] = e;
  }
  void counters(Counters& out) const override { out["spring_calls"] = double(calls_); }
  void save_state(std::ostream& os) const override { os.write(reinterpret_cast<const char*>(&calls_), sizeof calls_); }
  void load_state(std::istream& is) override { is.read(reinterpret_cast<char*>(&calls_), sizeof calls_); }

 private:
  ParticleSet set_;
  int vel_ = -1, x0_ = -1;
  double k_ = 1, blow_up_at_ = -1;
  long calls_ = 0, interrupt_at_call_ = -1;
};

ModuleBuilder spring_builder() {
  return [](const ConfigNode& root, const GlobalSettings& g) {
    std::vector<std::unique_ptr<Module>> m;
    m.push_back(std::make_unique<SpringModule>(root.child("springs"), g));
    return m;
  };
}

std::string write_case(const fs::path& dir, const std::string& extra = "", const std::string& time = "end: 1.0") {
  fs::create_directories(dir);
  const fs::path p = dir / "springs.yaml";
  std::ofstream(p) << "name: springs\n"
                      "domain: {min: [-1, -1, -1], max: [2, 2, 2]}\n"
                      "time: {" << time << "}\n"
                      "output: {interval: 0.1, probe_interval: 0.01}\n"
                      "springs: {count: 8, stiffness: 40" << extra << "}\n"
                      "probes:\n"
                      "  - {name: ux3, kind: displacement, body: springs, field: velocity, component: z, at: [0.35, 0.5, 0.5]}\n"
                      "  - {name: vsum, kind: sum, body: springs, field: velocity, component: x}\n";
  return p.string();
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

// Final state, bond-free module state, probes, energy and the frame series of two runs.
void expect_same_results(const fs::path& a, const fs::path& b) {
  const auto fa = io::CheckpointData::read((a / "checkpoint.chk").string());
  const auto fb = io::CheckpointData::read((b / "checkpoint.chk").string());
  EXPECT_EQ(fa.header.time, fb.header.time);
  EXPECT_EQ(fa.header.step, fb.header.step);
  ParticleSet sa("springs"), sb("springs");
  for (ParticleSet* s : {&sa, &sb}) {
    s->add_real("velocity", 3);
    s->add_real("initial_position", 3, kFieldCheckpoint);
  }
  fa.restore_set(sa);
  fb.restore_set(sb);
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t i = 0; i < sa.size(); ++i) {
    EXPECT_EQ(sa.position(i), sb.position(i));
    for (int k = 0; k < 3; ++k) EXPECT_EQ(sa.real(1, k)[i], sb.real(1, k)[i]);
  }
  EXPECT_EQ(fa.blobs, fb.blobs);
  EXPECT_EQ(slurp(a / "probes.csv"), slurp(b / "probes.csv"));
  EXPECT_EQ(slurp(a / "energy.csv"), slurp(b / "energy.csv"));
  EXPECT_EQ(slurp(a / "springs.pvd"), slurp(b / "springs.pvd"));
  EXPECT_EQ(slurp(a / "vtu" / "springs_000010.vtu"), slurp(b / "vtu" / "springs_000010.vtu"));
}

TEST(Driver, RunStoppedAtAnEndTimeAndRestartedMatchesUninterruptedRun) {
  const fs::path root = fs::temp_directory_path() / "mpspd_driver_restart";
  fs::remove_all(root);
  const std::string c = write_case(root, "", "end: 1.0, dt: 0.005");
  RunOptions full{c, (root / "full").string()};
  full.quiet = true;
  Simulation a(full, spring_builder());
  ASSERT_EQ(a.run(), RunStatus::completed) << a.message();

  RunOptions part = full;
  part.out_dir = (root / "split").string();
  part.overrides = {"time.end=0.4"};
  Simulation b(part, spring_builder());
  ASSERT_EQ(b.run(), RunStatus::completed) << b.message();
  RunOptions rest = full;
  rest.out_dir = part.out_dir;
  rest.restart = (root / "split" / "checkpoint.chk").string();
  Simulation c2(rest, spring_builder());
  ASSERT_EQ(c2.run(), RunStatus::completed) << c2.message();
  expect_same_results(root / "full", root / "split");
}

TEST(Driver, InterruptedAdaptiveRunRestartedMatchesUninterruptedRun) {
  const fs::path root = fs::temp_directory_path() / "mpspd_driver_interrupt";
  fs::remove_all(root);
  RunOptions full{write_case(root / "a"), (root / "full").string()};
  full.quiet = true;
  Simulation a(full, spring_builder());
  ASSERT_EQ(a.run(), RunStatus::completed) << a.message();

  RunOptions part{write_case(root / "b", ", interrupt_at_call: 37"), (root / "split").string()};
  part.quiet = true;
  Simulation b(part, spring_builder());
  ASSERT_EQ(b.run(), RunStatus::interrupted) << b.message();
  RunOptions rest = part;
  rest.restart = (root / "split" / "checkpoint.chk").string();
  Simulation c2(rest, spring_builder());
  ASSERT_EQ(c2.run(), RunStatus::completed) << c2.message();
  expect_same_results(root / "full", root / "split");
}

TEST(Driver, NaNStopsTheRunAndKeepsTheLastGoodState) {
  const fs::path root = fs::temp_directory_path() / "mpspd_driver_nan";
  fs::remove_all(root);
  const std::string c = write_case(root, ", blow_up_at: 0.55");
  RunOptions o{c, (root / "out").string()};
  o.quiet = true;
  Simulation s(o, spring_builder());
  EXPECT_EQ(s.run(), RunStatus::failed);
  EXPECT_NE(s.message().find("body 'springs'"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("particle 3"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("unstable"), std::string::npos) << s.message();
  ASSERT_TRUE(fs::exists(root / "out" / "last_good.chk"));
  const auto good = io::CheckpointData::read((root / "out" / "last_good.chk").string());
  EXPECT_LE(good.header.time, 0.55);
  EXPECT_GE(good.header.time, 0.45);
  EXPECT_NE(slurp(root / "out" / "summary.json").find("\"failed\""), std::string::npos);
}

TEST(Driver, LeavingTheDomainStopsTheRun) {
  const fs::path root = fs::temp_directory_path() / "mpspd_driver_domain";
  fs::remove_all(root);
  const std::string c = write_case(root);
  RunOptions o{c, (root / "out").string()};
  o.quiet = true;
  o.overrides = {"domain.max=[0.6, 2, 2]"};  // the outer springs swing past x = 0.6
  Simulation s(o, spring_builder());
  EXPECT_EQ(s.run(), RunStatus::failed);
  EXPECT_NE(s.message().find("left the domain"), std::string::npos) << s.message();
}

TEST(Driver, ProbesAndFramesFollowTheOutputPlan) {
  const fs::path root = fs::temp_directory_path() / "mpspd_driver_plan";
  fs::remove_all(root);
  const std::string c = write_case(root, "", "end: 1.0, dt_max: 0.004");
  RunOptions o{c, (root / "out").string()};
  o.quiet = true;
  Simulation s(o, spring_builder());
  ASSERT_EQ(s.run(), RunStatus::completed);
  std::ifstream in(root / "out" / "probes.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "time,ux3,vsum");
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_GE(rows, 100);  // every 0.01 s over 1 s, plus t = 0
  EXPECT_LE(rows, 102);
  int frames = 0;
  for (const auto& e : fs::directory_iterator(root / "out" / "vtu")) frames += e.path().extension() == ".vtu";
  EXPECT_EQ(frames, 11);
  const std::string summary = slurp(root / "out" / "summary.json");
  for (const char* key : {"\"steps\"", "\"phases_s\"", "\"springs\"", "\"spring_calls\"", "\"wall_time_s\""})
    EXPECT_NE(summary.find(key), std::string::npos) << key;
}

TEST(Driver, UnknownProbeBodyIsAnInputError) {
  const fs::path root = fs::temp_directory_path() / "mpspd_driver_probe";
  fs::remove_all(root);
  const std::string c = write_case(root);
  RunOptions o{c, (root / "out").string()};
  o.overrides = {"probes.0.body=sprongs"};
  try {
    Simulation s(o, spring_builder());
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no body named 'sprongs'"), std::string::npos) << e.what();
  }
}
