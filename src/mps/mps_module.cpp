#include "mps/mps_module.hpp"

#include <cmath>
#include <limits>

#include "core/cell_grid.hpp"
#include "core/log.hpp"
#include "geometry/lattice.hpp"
#include "geometry/shape.hpp"

namespace mpspd::mps {

MpsParams read_mps_params(const ConfigNode& f, const GlobalSettings& g) {
  MpsParams p;
  p.dp = f.positive("spacing");
  p.density = f.positive("density", 1000.0);
  p.viscosity = f.get<double>("viscosity", 8.9e-4);
  if (p.viscosity < 0) f.fail_key("viscosity", "must not be negative");
  p.re_pnd = f.positive("re_pnd", 2.01);
  p.re_lap = f.positive("re_lap", 4.1);
  p.clamp_negative_pressure = f.get<bool>("clamp_negative_pressure", true);
  p.portable_loops = f.get<bool>("portable_loops", false);
  if (auto c = f.find("collision")) {
    p.collision_distance = c->get<double>("distance", 0.5);
    p.restitution = c->get<double>("restitution", 0.2);
    p.collide_before_pressure = c->get<bool>("before_pressure", true);
    if (p.collision_distance < 0 || p.collision_distance >= 1) c->fail_key("distance", "must lie in [0, 1) (in dp)");
    p.wall_collision_distance = c->get<double>("wall_distance", p.collision_distance);
    if (p.wall_collision_distance < 0 || p.wall_collision_distance >= 1)
      c->fail_key("wall_distance", "must lie in [0, 1) (in dp)");
  }
  p.difference_gradient = f.choice("gradient", {"sum", "difference"}, "sum") == "difference";
  p.extrapolate_wall_pressure = f.choice("wall_pressure", {"ppe", "extrapolate"}, "ppe") == "extrapolate";
  p.sort_interval = f.get<int>("sort_interval", 20);
  p.skin = f.get<double>("neighbour_skin", 0.7);
  if (p.skin < 0) f.fail_key("neighbour_skin", "must not be negative");
  p.remove_escaped = f.choice("escape", {"remove", "stop"}, "remove") == "remove";
  p.energy_guard = f.get<double>("energy_guard", 1.0);
  if (p.energy_guard < 0) f.fail_key("energy_guard", "must not be negative (0 switches the check off)");
  if (auto ppe = f.find("ppe")) {
    p.gamma = ppe->get<double>("gamma", 0.01);
    if (p.gamma < 0 || p.gamma > 1) ppe->fail_key("gamma", "must lie in [0, 1]");
    p.solver = ppe->choice("solver", {"cg"}, "cg");
    p.preconditioner = ppe->choice("preconditioner", {"jacobi", "twolevel", "sgs", "ic", "none"}, "twolevel");
    p.coarse_cell = ppe->positive("coarse_cell", 4.0);
    p.coarse_interval = ppe->get<int>("coarse_interval", 1);
    if (p.coarse_interval < 1) ppe->fail_key("coarse_interval", "must be at least 1 (1: a new coarse factor every step)");
    p.tolerance = ppe->positive("tolerance", 1e-6);
    p.max_iterations = ppe->get<int>("max_iterations", 2000);
    if (p.max_iterations < 1) ppe->fail_key("max_iterations", "must be at least 1");
    p.compressibility = ppe->get<double>("compressibility", 0.45e-9);
    if (p.compressibility < 0) ppe->fail_key("compressibility", "must not be negative");
    p.wall_wall_coupling = ppe->get<bool>("wall_wall", true);
    p.wall_divergence_all = ppe->choice("wall_divergence", {"fluid", "all"}, "fluid") == "all";
    p.stop_on_nonconvergence = ppe->choice("on_failure", {"warn", "stop"}, "warn") == "stop";
  }
  if (auto s = f.find("surface")) {
    p.beta = s->positive("beta", 0.8);
    p.alpha = s->positive("alpha", 0.9);
    p.asymmetry_below = s->positive("asymmetry_below", std::numeric_limits<double>::infinity());
  }
  p.gravity = g.gravity;
  p.domain = g.domain;
  return p;
}

namespace {

/// Keeps the first of any points closer than `tol` to an earlier one (or to a point of `other`).
std::vector<std::uint8_t> unique_points(const std::vector<Vec3>& pts, const std::vector<Vec3>& other, double tol) {
  std::vector<Vec3> all = other;
  all.insert(all.end(), pts.begin(), pts.end());
  std::vector<double> x(all.size()), y(all.size()), z(all.size());
  Aabb box{{1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}};
  for (std::size_t i = 0; i < all.size(); ++i) {
    x[i] = all[i].x, y[i] = all[i].y, z[i] = all[i].z;
    box.lo = cwise_min(box.lo, all[i]), box.hi = cwise_max(box.hi, all[i]);
  }
  std::vector<std::uint8_t> keep(pts.size(), 1);
  if (all.empty()) return keep;
  CellGrid grid;
  grid.build(x.data(), y.data(), z.data(), all.size(), 2 * tol, box);
  const std::size_t off = other.size();
  for (std::size_t k = 0; k < pts.size(); ++k)
    grid.for_each_candidate(pts[k], tol, [&](std::uint32_t j) {
      const bool earlier = j < off || (j - off < k && keep[j - off]);
      if (earlier && norm2(all[j] - pts[k]) < tol * tol) keep[k] = 0;
    });
  return keep;
}

class MpsModule : public Module {
 public:
  explicit MpsModule(std::unique_ptr<MpsSolver> s, double cfl) : s_(std::move(s)), cfl_(cfl) {}
  std::string name() const override { return "mps"; }
  std::vector<ParticleSet*> bodies() override { return {&s_->fluid(), &s_->walls()}; }
  void initialize(double) override { s_->initialize(); }
  double stable_dt() const override { return s_->stable_dt(cfl_); }
  void advance(double, double dt, PhaseTimers& timers) override { s_->step(dt, timers); }
  void check_stability(double time) override { s_->check_energy(time); }
  void energies(std::map<std::string, double>& out) const override {
    out["fluid_kinetic"] = s_->kinetic_energy();
    out["fluid_potential"] = s_->potential_energy();
  }
  void counters(Counters& out) const override {
    const MpsTotals& t = s_->totals();
    out["mps.steps"] = double(t.steps);
    out["mps.ppe_iterations"] = double(t.ppe_iterations);
    out["mps.ppe_nonconverged"] = double(t.ppe_nonconverged);
    out["mps.ppe_residual_max"] = t.ppe_residual_max;
    out["mps.ppe_last_iterations"] = t.last_iterations;
    out["mps.ppe_last_residual"] = t.last_residual;
    out["mps.ppe_unknowns"] = double(t.last_unknowns);
    out["mps.ppe_last_nonzeros"] = double(t.last_nonzeros);
    out["mps.removed_particles"] = double(t.removed);
    out["mps.collisions"] = double(t.collisions);
    out["mps.list_builds"] = double(t.list_builds);
    out["mps.ppe_preconditioner_builds"] = double(t.preconditioner_builds);
  }
  void save_state(std::ostream& out) const override {
    const MpsTotals& t = s_->totals();
    out.write(reinterpret_cast<const char*>(&t), sizeof t);
    s_->pressure_solver().save_state(out);  // a kept preconditioner (the same bits after a restart)
  }
  void load_state(std::istream& in) override {
    MpsTotals& t = s_->totals();
    in.read(reinterpret_cast<char*>(&t), sizeof t);
    // The totals are stored as one raw record: a record of another size was written by another build.
    if (in.gcount() != std::streamsize(sizeof t))
      throw InputError("checkpoint: the MPS module's state has the wrong size (written by another mpspd build?)");
    s_->pressure_solver().load_state(in);
    if (in.peek() != std::char_traits<char>::eof())
      throw InputError("checkpoint: the MPS module's state has the wrong size (written by another mpspd build?)");
  }

 private:
  std::unique_ptr<MpsSolver> s_;
  double cfl_;
};

}  // namespace

std::unique_ptr<MpsSolver> build_mps_solver(const ConfigNode& f, const GlobalSettings& g) {
  auto s = std::make_unique<MpsSolver>(read_mps_params(f, g));
  const double dp = s->params().dp;
  const Vec3 origin = f.vec3("lattice_origin", Vec3{0, 0, 0});
  // Walls: tanks and solid shapes, each with its layers (1 = wall particles, deeper = dummy).
  std::vector<Vec3> wall_pts;
  std::vector<int> wall_layer;
  if (auto walls = f.find("walls")) {
    if (!walls->is_sequence()) walls->fail("expected a list of walls");
    for (std::size_t k = 0; k < walls->size(); ++k) {
      const ConfigNode w = walls->at(k);
      const int layers = w.get<int>("layers", 3);
      if (layers < 1) w.fail_key("layers", "must be at least 1");
      std::shared_ptr<geometry::Shape> solid;
      if (auto t = w.find("tank")) {
        const Aabb inner{t->vec3("min"), t->vec3("max")};
        solid = geometry::make_tank_shell(inner, dp, layers, t->get<bool>("open_top", true));
      } else {
        solid = geometry::parse_shape(w);
      }
      std::vector<Vec3> pts;
      std::vector<int> lay;
      geometry::fill_layers(*solid, dp, layers, pts, lay, origin);
      const auto keep = unique_points(pts, wall_pts, 0.5 * dp);
      for (std::size_t i = 0; i < pts.size(); ++i)
        if (keep[i]) wall_pts.push_back(pts[i]), wall_layer.push_back(lay[i]);
    }
  }
  // Fluid: the union of the regions, minus lattice points taken by walls.
  const ConfigNode regions = f.child("regions");
  if (!regions.is_sequence() || regions.size() == 0) regions.fail("expected a list of shapes (where the water is)");
  geometry::Region water;
  for (std::size_t k = 0; k < regions.size(); ++k) water.add.push_back(geometry::parse_shape(regions.at(k)));
  std::vector<Vec3> fluid_pts = geometry::fill(water, dp, origin);
  const auto keep = unique_points(fluid_pts, wall_pts, 0.5 * dp);
  std::vector<Vec3> kept;
  for (std::size_t i = 0; i < fluid_pts.size(); ++i)
    if (keep[i]) kept.push_back(fluid_pts[i]);
  if (kept.empty()) regions.fail("the regions hold no fluid particle at this spacing");
  // Wall particles in cell order (the order the fluid is sorted into): the sweeps gather a
  // row's wall neighbours by index, and in the generation order (shape by shape, layer by
  // layer) neighbouring wall particles lie far apart in memory; the viscosity loop paid about
  // 2.5x a fluid neighbour for each (docs/performance.md, "Round 5"). Rigid walls only: the
  // structural particles a coupled case appends later keep their order (the maps index them).
  if (!wall_pts.empty()) {
    std::vector<double> wx(wall_pts.size()), wy(wall_pts.size()), wz(wall_pts.size());
    Aabb box{wall_pts[0], wall_pts[0]};
    for (std::size_t i = 0; i < wall_pts.size(); ++i) {
      wx[i] = wall_pts[i].x, wy[i] = wall_pts[i].y, wz[i] = wall_pts[i].z;
      box.lo = cwise_min(box.lo, wall_pts[i]), box.hi = cwise_max(box.hi, wall_pts[i]);
    }
    CellGrid grid;
    grid.build(wx.data(), wy.data(), wz.data(), wall_pts.size(), 0.5 * s->lap_constants().re, box);
    std::vector<Vec3> pts(wall_pts.size());
    std::vector<int> lay(wall_pts.size());
    for (std::size_t k = 0; k < pts.size(); ++k) pts[k] = wall_pts[grid.sorted()[k]], lay[k] = wall_layer[grid.sorted()[k]];
    wall_pts.swap(pts), wall_layer.swap(lay);
  }
  s->add_walls(wall_pts, wall_layer, true);
  s->add_fluid(kept);
  s->fluid().set_spacing(dp);
  s->walls().set_spacing(dp);
  log_info("MPS: {} fluid and {} wall particles, dp = {} m, n0 = {:.4f} / {:.4f}, lambda = {:.4g} m^2", kept.size(),
           wall_pts.size(), dp, s->pnd_constants().n0, s->lap_constants().n0, s->lap_constants().lambda);
  return s;
}

std::unique_ptr<Module> make_mps_module(const ConfigNode& fluid, const GlobalSettings& g) {
  return std::make_unique<MpsModule>(build_mps_solver(fluid, g), g.cfl);
}

}  // namespace mpspd::mps
