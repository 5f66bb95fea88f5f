#include "coupling/fsi_module.hpp"

#include <cmath>
#include <limits>
#include <fmt/format.h>

#include "contact/fragments.hpp"
#include "contact/obstacle_contact.hpp"
#include "contact/particle_contact.hpp"
#include "core/cell_grid.hpp"
#include "core/binary_io.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "coupling/coupling_settings.hpp"
#include "coupling/interface_map.hpp"
#include "coupling/structural_particles.hpp"
#include "coupling/subcycling.hpp"
#include "coupling/surface_normals.hpp"
#include "coupling/transfer.hpp"
#include "geometry/lattice.hpp"
#include "mps/mps_module.hpp"
#include "pd/pd_module.hpp"

namespace mpspd::coupling {

namespace {

using Arr3 = std::vector<double>[3];

template <class T>
void put(std::ostream& out, const T& v) { put_raw(out, v); }
template <class T>
void take(std::istream& in, T& v) { take_raw(in, v, "fsi"); }

// One structure as both views: its PD body and its range of MPS structural particles.
struct Link {
  std::size_t body = 0;
  std::size_t begin = 0, end = 0;  // range in the MPS walls set
  Arr3 X;                          // reference positions of the structural particles
  std::vector<std::int32_t> nearest, owner, layer;  // nearest PD particle; owner after fracture
  std::vector<std::uint32_t> fragment_size;
  std::vector<std::uint8_t> anchored;  // PD particles that may carry MPS particles (update_anchors)
  std::size_t loose = 0;               // PD particles that are not anchored
  std::vector<double> ref_indicator;
  InterfaceMap motion, force_map;
  bool force_is_motion = false;    // PtoP and `force: consistent` share one map
  Arr3 g, mps_force, mps_normal, fluid_force;
  Arr3 px, pv;                     // predicted PD state of a sub-step, for contact
  std::vector<std::uint8_t> surface;
  std::vector<std::int32_t> fragment;
  std::size_t fragments = 1;
  std::uint64_t broken_seen = 0;
  bool maps_rebuilt = false;       // after_fracture rebuilt the maps in this coupled step
  Arr3 x_before;                   // structural particles' positions before the sub-cycles (step_mean)
  contact::ContactLaw law;
  contact::ParticleContact pair_contact;
  std::size_t n() const { return end - begin; }
  const InterfaceMap& force() const { return force_is_motion ? motion : force_map; }
};

const double* const* cptr(const Arr3& a, const double* (&buf)[3]) {
  for (int c = 0; c < 3; ++c) buf[c] = a[c].data();
  return buf;
}

class FsiModule : public Module {
 public:
  FsiModule(const ConfigNode& root, const GlobalSettings& g) : pd_(g.gravity) {
    const ConfigNode fluid = root.child("fluid");
    const ConfigNode structures = root.child("structures");
    settings_ = read_coupling_settings(root.child("coupling"));
    if (!(g.dt > 0))
      root.fail("a coupled case needs a fixed fluid step: give time.dt (the PD steps sub-cycle inside it)");
    fluid_ = mps::build_mps_solver(fluid, g);
    cfl_ = g.cfl;
    const double dp = fluid_->params().dp;
    if (!structures.is_sequence() || structures.size() == 0) structures.fail("expected a non-empty list of structures");
    pd_step_ = std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s < structures.size(); ++s) {
      const ConfigNode node = structures.at(s);
      double time_step = 0;
      pd::Body body = pd::parse_structure(node, g, time_step);
      // Check each structure's step against the fluid's, naming both keys.
      SubCycler check(g.dt, time_step, "time.dt", fmt::format("structures[{}].time_step", s));
      pd_step_ = std::min(pd_step_, check.structure_dt());
      if (settings_.method == Method::ptop && std::abs(body.spacing() - dp) > 1e-9 * dp)
        node.fail_key("spacing", fmt::format("coupling.method ptop needs the structure's spacing equal to the "
                                             "fluid's ({:g} m); use kfbi for other ratios", dp));
      // The fluid's view: structural particles from the same shape, on the fluid's lattice
      // (for PtoP that must also be the structure's lattice).
      const Vec3 lattice = fluid.vec3("lattice_origin", {});
      if (settings_.method == Method::ptop) {
        const Vec3 d = pd::lattice_origin(node, body.spacing()) - lattice;
        for (int c = 0; c < 3; ++c)
          if (std::abs(d[c] / dp - std::round(d[c] / dp)) > 1e-6)
            node.fail_key("origin", "coupling.method ptop needs the structure on the fluid's lattice "
                                    "(origin and fluid.lattice_origin a whole number of spacings apart)");
      }
      // PtoP pairs each PD particle with the MPS structural particle at its lattice point; a
      // perturbed lattice (docs/pd.md, "Lattice bias") has none there. KFBI interpolates by distance.
      if (settings_.method == Method::ptop && node.get<double>("lattice_perturbation", 0.0) > 0)
        node.fail_key("lattice_perturbation", "coupling.method ptop needs the structure's particles on their "
                                              "lattice points; use kfbi with a perturbed lattice");
      std::vector<Vec3> pts;
      std::vector<int> lay;
      const auto shape = geometry::parse_shape(node.child("shape"));
      make_structural_particles(*shape, dp, settings_.layers, pts, lay, lattice);
      drop_points_on_walls(pts, lay, dp);
      remove_fluid_inside(*shape);
      Link L;
      L.body = pd_.bodies().size();
      L.begin = fluid_->walls().size();
      fluid_->add_walls(pts, lay);
      L.end = fluid_->walls().size();
      for (int c = 0; c < 3; ++c) L.X[c].resize(pts.size()), L.x_before[c].resize(pts.size());
      for (std::size_t i = 0; i < pts.size(); ++i)
        for (int c = 0; c < 3; ++c) L.X[c][i] = pts[i][c];
      L.layer.assign(lay.begin(), lay.end());
      pd_.add_body(std::move(body));
      links_.push_back(std::move(L));
    }
    if (settings_.contact.enabled && settings_.contact.fluid_walls) add_fluid_walls_as_obstacles(fluid, dp);
    for (auto& L : links_) {
      const pd::Body& b = pd_.bodies()[L.body];
      const double mass = b.material().density * b.volume();
      L.law = contact::law_for(settings_.contact, mass, 0.5 * b.spacing());
      if (settings_.contact.enabled) {
        const double tc = contact::contact_duration(L.law, mass);
        if (pd_step_ > tc / 20)
          log_warn("fsi: structure '{}': the PD step {:.3g} s resolves a contact ({:.3g} s) with fewer than 20 steps; "
                   "lower coupling.contact.impact_speed or raise max_overlap",
                   b.name(), pd_step_, tc);
      }
    }
    dt_fluid_ = g.dt;
  }

  std::string name() const override { return "fsi"; }

  std::vector<ParticleSet*> bodies() override {
    std::vector<ParticleSet*> v{&fluid_->fluid(), &fluid_->walls()};
    for (auto& b : pd_.bodies()) v.push_back(&b.particles());
    return v;
  }

  void initialize(double time) override {
    pd_.initialize(time);
    for (auto& L : links_) setup_link(L);
    fluid_->initialize();
  }

  double stable_dt() const override { return std::min(dt_fluid_, fluid_->stable_dt(cfl_)); }

  void advance(double time, double dt, PhaseTimers& timers) override {
    // The driver's step is the fluid's (shorter only to land on the end time).
    const int n = std::max(1, int(std::ceil(dt / pd_step_ * (1 - 1e-12))));
    const SubCycler cycle(dt, dt / n, "time.dt", "structure time step");
    dt_fluid_step_ = dt;
    cycle.advance(
        time, [&](double, double h) { fluid_->step(h, timers); },
        [&](double) {
          auto s = timers.scope("coupling.to_structure");
          for (auto& L : links_) fluid_to_structure(L);
        },
        [&](double t, double h) {
          {
            auto s = timers.scope("contact");
            for (auto& L : links_) contact_forces(L, t, h);
          }
          pd_.set_time(t);
          pd_.step(h, &timers);
        },
        [&](double t) {
          pd_.set_time(t);
          auto s = timers.scope("coupling.to_fluid");
          bool types_changed = false;
          for (auto& L : links_) types_changed |= after_fracture(L);
          for (auto& L : links_) structure_to_fluid(L);
          if (types_changed) fluid_->initialize();  // dummy pressure sources follow the new wall particles
        });
    fluid_force_total_ = last_fluid_force_;
  }

  void check_stability(double time) override {
    if (structure_cap_ < 0) structure_cap_ = structure_available_energy();
    fluid_->check_energy(time, structure_cap_);
  }

  void energies(std::map<std::string, double>& out) const override {
    out["fluid_kinetic"] = fluid_->kinetic_energy();
    out["fluid_potential"] = fluid_->potential_energy();
    const pd::EnergyTotals e = pd_.energies();
    out["structure_initial"] = e.initial;
    out["structure_external_work"] = e.external_work;
    out["structure_kinetic"] = e.kinetic;
    out["structure_gravitational"] = e.gravitational;
    out["structure_strain"] = e.strain;
    out["structure_fracture"] = e.fracture;
    out["structure_damping"] = e.damping;
  }

  void counters(Counters& out) const override {
    const mps::MpsTotals& t = fluid_->totals();
    out["mps.steps"] = double(t.steps);
    out["mps.ppe_iterations"] = double(t.ppe_iterations);
    out["mps.ppe_nonconverged"] = double(t.ppe_nonconverged);
    out["mps.removed_particles"] = double(t.removed);
    out["mps.ppe_preconditioner_builds"] = double(t.preconditioner_builds);
    std::uint64_t broken = 0;
    std::size_t fragments = 0, fallbacks = 0, dropped = 0, loose = 0;
    for (const auto& L : links_) {
      broken += pd_.bodies()[L.body].broken_bonds() / 2;
      fragments += L.fragments;
      fallbacks += L.force().fallback_rows;
      dropped += L.force().dropped_rows;
      loose += L.loose;
    }
    out["pd.broken_bonds"] = double(broken);
    out["fsi.fragments"] = double(fragments);
    out["fsi.map_rebuilds"] = double(map_rebuilds_);
    out["fsi.force_fallback_rows"] = double(fallbacks);
    out["fsi.force_dropped_rows"] = double(dropped);
    out["fsi.loose_pd_particles"] = double(loose);
    out["fsi.fluid_kept_out"] = double(kept_out_);
    out["fsi.fluid_force_x"] = fluid_force_total_.x;
    out["fsi.fluid_force_y"] = fluid_force_total_.y;
    out["fsi.fluid_force_z"] = fluid_force_total_.z;
  }

  std::size_t memory_bytes() const override {
    std::size_t b = 0;
    for (const auto& L : links_)
      b += L.motion.memory_bytes() + L.force_map.memory_bytes() + L.pair_contact.memory_bytes();
    for (const auto& body : pd_.bodies()) b += body.bonds().memory_bytes();
    return b;
  }

  std::vector<std::string> describe() const override {
    std::vector<std::string> d;
    d.push_back(fmt::format("coupling {} (r_ei {:g} dp, motion {}, force {}), fluid dp {:g} m, dt {:g} s, PD step {:g} s "
                            "({} sub-steps), contact {}",
                            settings_.method == Method::ptop ? "ptop" : "kfbi", settings_.radius,
                            settings_.motion == Interpolation::linear ? "linear" : "shepard",
                            settings_.force == ForceMap::surface ? "surface" : "consistent", fluid_->params().dp,
                            dt_fluid_, pd_step_, int(std::lround(dt_fluid_ / pd_step_)),
                            settings_.contact.enabled ? "on" : "off"));
    if (settings_.contact.enabled) {
      std::string names;
      for (const auto& ob : settings_.contact.obstacles) names += (names.empty() ? "" : ", ") + ob.name;
      d.push_back(fmt::format("contact obstacles: {}", names.empty() ? "none" : names));
    }
    for (const auto& L : links_)
      d.push_back(fmt::format("structure '{}': {} PD particles, {} MPS structural particles",
                              pd_.bodies()[L.body].name(), pd_.bodies()[L.body].particles().size(), L.n()));
    return d;
  }

  // Bond flags and energy accumulators, as the PD module keeps them; the MPS totals and PPE solver state.
  void save_state(std::ostream& out) const override {
    const mps::MpsTotals& t = fluid_->totals();
    out.write(reinterpret_cast<const char*>(&t), sizeof t);
    fluid_->pressure_solver().save_state(out);  // a kept preconditioner (the same bits after a restart)
    for (const auto& b : pd_.bodies()) {
      const auto& f = b.bonds();
      put(out, std::uint64_t(f.bonds()));
      out.write(reinterpret_cast<const char*>(f.intact.data()), f.intact.size());
      put(out, std::uint64_t(b.broken_bonds()));
      const pd::BodyEnergy& e = b.energy();
      put(out, e.external_work), put(out, e.fracture), put(out, e.damping), put(out, e.initial);
      put(out, e.contact_dissipation);
    }
  }

  void load_state(std::istream& in) override {
    mps::MpsTotals& t = fluid_->totals();
    in.read(reinterpret_cast<char*>(&t), sizeof t);
    if (in.gcount() != std::streamsize(sizeof t)) throw RunError("fsi: checkpoint state is truncated");
    fluid_->pressure_solver().load_state(in);
    for (auto& b : pd_.bodies()) {
      if (b.bonds().particles() != b.particles().size()) b.build_bonds();
      std::uint64_t count = 0, broken = 0;
      take(in, count);
      if (count != b.bonds().bonds()) throw RunError("fsi: checkpoint bond count differs for '" + b.name() + "'");
      in.read(reinterpret_cast<char*>(b.bonds().intact.data()), b.bonds().intact.size());
      take(in, broken);
      b.set_broken_bonds(broken);
      pd::BodyEnergy& e = b.energy();
      take(in, e.external_work), take(in, e.fracture), take(in, e.damping), take(in, e.initial);
      take(in, e.contact_dissipation);
      e.initial_recorded = true;
    }
  }

 private:
  // The fluid's walls as contact obstacles, built as the MPS module builds them (a tank
  // shell, or a solid shape): fragments then stop at the same faces the water does.
  void add_fluid_walls_as_obstacles(const ConfigNode& fluid, double dp) {
    auto walls = fluid.find("walls");
    if (!walls || !walls->is_sequence()) return;
    for (std::size_t k = 0; k < walls->size(); ++k) {
      const ConfigNode w = walls->at(k);
      const int layers = std::max(1, w.get<int>("layers", 3));
      contact::RigidObstacle ob;
      ob.name = fmt::format("fluid.walls[{}]", k);
      if (auto t = w.find("tank"))
        ob.shape = geometry::make_tank_shell({t->vec3("min"), t->vec3("max")}, dp, layers, t->get<bool>("open_top", true));
      else
        ob.shape = geometry::parse_shape(w);
      settings_.contact.obstacles.push_back(std::move(ob));
    }
  }

  // A structure held in a wall (a clamped base in the tank floor) would put structural
  // particles on wall particles: the wall's particles stay, the structure's are dropped there.
  void drop_points_on_walls(std::vector<Vec3>& pts, std::vector<int>& lay, double dp) {
    const ParticleSet& w = fluid_->walls();
    if (w.size() == 0 || pts.empty()) return;
    CellGrid grid;
    grid.build(w.x(), w.y(), w.z(), w.size(), dp, w.bounds());
    std::size_t kept = 0;
    const double tol2 = 0.25 * dp * dp;
    for (std::size_t k = 0; k < pts.size(); ++k) {
      bool taken = false;
      grid.for_each_candidate(pts[k], 0.5 * dp, [&](std::uint32_t j) { taken |= norm2(w.position(j) - pts[k]) < tol2; });
      if (taken) continue;
      pts[kept] = pts[k], lay[kept] = lay[k], ++kept;
    }
    if (kept < pts.size()) log_info("fsi: {} structural particles fall on wall particles and are left out", pts.size() - kept);
    pts.resize(kept), lay.resize(kept);
  }

  // Fluid lattice points inside a structure would sit on its structural particles.
  void remove_fluid_inside(const geometry::Shape& shape) {
    ParticleSet& f = fluid_->fluid();
    std::vector<std::uint8_t> keep(f.size(), 1);
    std::size_t removed = 0;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (shape.signed_distance(f.position(i)) <= 1e-9 * fluid_->params().dp) keep[i] = 0, ++removed;
    if (removed) f.compact(keep);
  }

  contact::BondGraph graph(const pd::Body& b) const {
    const auto& f = b.bonds();
    return {f.offset.data(), f.neighbor.data(), f.intact.data(), f.particles()};
  }

  // Surface vectors, surface flags and fragments of the current state.
  void update_surface(Link& L) {
    const pd::Body& b = pd_.bodies()[L.body];
    const ParticleSet& s = b.particles();
    const std::size_t np = s.size();
    for (int c = 0; c < 3; ++c) L.g[c].resize(np);
    const double* x[3] = {s.x(), s.y(), s.z()};
    double* g[3] = {L.g[0].data(), L.g[1].data(), L.g[2].data()};
    pd_surface_vectors(x, graph(b), b.bonds().length.data(), b.spacing(), b.horizon(), g);
    L.surface.resize(np);
    const double* cg[3] = {g[0], g[1], g[2]};
    mark_surface(cg, np, settings_.surface_threshold * flat_face_indicator(b.spacing(), b.horizon()),
                 L.surface.data());
  }

  void build_maps(Link& L) {
    ++map_rebuilds_;
    const pd::Body& b = pd_.bodies()[L.body];
    const ParticleSet& s = b.particles();
    const PointCloud mps{L.X[0].data(), L.X[1].data(), L.X[2].data(), L.n()};
    PdPoints pd;
    pd.x0 = s.real(b.f_initial, 0), pd.y0 = s.real(b.f_initial, 1), pd.z0 = s.real(b.f_initial, 2);
    pd.n = s.size();
    if (settings_.method == Method::ptop) {
      if (L.motion.n_rows == 0) builder_.point_to_point(mps, pd.cloud(), 1e-6 * fluid_->params().dp, L.motion);
      L.force_is_motion = true;
      return;
    }
    pd.bonds = graph(b);
    pd.anchored = L.anchored.empty() ? nullptr : L.anchored.data();
    const double radius = settings_.radius * fluid_->params().dp;
    builder_.build(mps, pd, L.owner.data(), {radius, settings_.motion}, L.motion);
    L.force_is_motion = settings_.force == ForceMap::consistent;
    if (!L.force_is_motion) {
      pd.eligible = L.surface.data();
      builder_.build(mps, pd, L.owner.data(), {radius, Interpolation::shepard, true}, L.force_map);
    }
  }

  void setup_link(Link& L) {
    pd::Body& b = pd_.bodies()[L.body];
    const ParticleSet& s = b.particles();
    const std::size_t np = s.size(), n = L.n();
    const PointCloud mps{L.X[0].data(), L.X[1].data(), L.X[2].data(), n};
    const PointCloud pd0{s.real(b.f_initial, 0), s.real(b.f_initial, 1), s.real(b.f_initial, 2), np};
    builder_.find_owners(mps, pd0, L.nearest);
    update_surface(L);
    L.fragment.resize(np);
    L.fragments = contact::label_fragments(graph(b), L.fragment.data(), scratch_u32_);
    L.owner = L.nearest;
    update_anchors(L);  // a restart may resume with broken bonds
    L.motion = {};
    build_maps(L);
    for (int c = 0; c < 3; ++c) {
      L.mps_force[c].assign(n, 0), L.mps_normal[c].assign(n, 0), L.fluid_force[c].assign(np, 0);
    }
    reference_indicator(L);
    L.broken_seen = b.broken_bonds();
    // The structural particles' types are those of the last update: by layer at the start
    // (MpsSolver::add_walls), from the checkpoint on a restart (recomputing them at the restored
    // positions would judge the ghosts at other surface vectors than the run did).
    structure_to_fluid(L);
  }

  // The surface indicator of the intact body in its reference configuration, which ghost
  // particles are judged against (update_structural_types). Computed from the reference
  // positions with every bond intact, so a restart after fracture gets the values of the start
  // (the current bonds and positions would make the crack faces part of the reference).
  void reference_indicator(Link& L) {
    const pd::Body& b = pd_.bodies()[L.body];
    const ParticleSet& s = b.particles();
    const auto& f = b.bonds();
    const std::size_t np = s.size();
    std::vector<std::uint8_t> all(f.intact.size(), 1);
    const contact::BondGraph intact{f.offset.data(), f.neighbor.data(), all.data(), f.particles()};
    const double* x0[3] = {s.real(b.f_initial, 0), s.real(b.f_initial, 1), s.real(b.f_initial, 2)};
    Arr3 g0;
    for (int c = 0; c < 3; ++c) g0[c].resize(np);
    double* g[3] = {g0[0].data(), g0[1].data(), g0[2].data()};
    pd_surface_vectors(x0, intact, f.length.data(), b.spacing(), b.horizon(), g);
    InterfaceMap map;
    if (settings_.method == Method::kfbi) {
      const PointCloud mps{L.X[0].data(), L.X[1].data(), L.X[2].data(), L.n()};
      PdPoints pd;
      pd.x0 = x0[0], pd.y0 = x0[1], pd.z0 = x0[2], pd.n = np;
      pd.bonds = intact;
      builder_.build(mps, pd, L.nearest.data(), {settings_.radius * fluid_->params().dp, settings_.motion}, map);
    }
    L.ref_indicator.resize(L.n());
    const double* cg[3];
    structural_indicator(settings_.method == Method::kfbi ? map : L.motion, cptr(g0, cg), L.ref_indicator.data());
  }

  // PD particles that can carry an MPS particle's load (coupling::mark_anchored: in a fragment of
  // at least (dp/dx)^3 particles and, where dp > dx, with at least half the intact bonds of an
  // intact lattice's corner particle), and owners moved off the others
  // (MapBuilder::own_by_anchored). PtoP never re-owns: dp = dx, every PD particle has its MPS twin.
  void update_anchors(Link& L) {
    if (settings_.method == Method::ptop) return;
    const pd::Body& b = pd_.bodies()[L.body];
    const ParticleSet& s = b.particles();
    const double ratio = fluid_->params().dp / b.spacing();
    const auto min_fragment = std::max<std::size_t>(1, std::size_t(std::ceil(ratio * ratio * ratio - 1e-9)));
    // At dp <= dx a PD particle is at least an MPS particle's size and carries its own face's load.
    const std::uint32_t min_bonds = ratio > 1 + 1e-9 ? lattice_corner_bonds(b.horizon() / b.spacing()) / 2 : 0;
    L.loose = mark_anchored(graph(b), L.fragment.data(), min_fragment, min_bonds, L.fragment_size, L.anchored);
    const PointCloud mps{L.X[0].data(), L.X[1].data(), L.X[2].data(), L.n()};
    const PointCloud pd0{s.real(b.f_initial, 0), s.real(b.f_initial, 1), s.real(b.f_initial, 2), s.size()};
    builder_.own_by_anchored(mps, pd0, L.nearest.data(), L.anchored.data(), settings_.radius * fluid_->params().dp,
                             L.owner);
  }

  double ghost_threshold(const pd::Body& b) const {
    return settings_.ghost_threshold * flat_face_indicator(b.spacing(), b.horizon());
  }

  void fluid_to_structure(Link& L) {
    update_surface(L);  // normals of the current configuration
    ParticleSet& w = fluid_->walls();
    const double* g[3];
    double* nrm[3] = {L.mps_normal[0].data(), L.mps_normal[1].data(), L.mps_normal[2].data()};
    structural_normals(L.force(), cptr(L.g, g), nrm);
    wetted_normals(L, nrm);
    const double* cn[3] = {nrm[0], nrm[1], nrm[2]};
    double* f[3] = {L.mps_force[0].data(), L.mps_force[1].data(), L.mps_force[2].data()};
    const double dp = fluid_->params().dp;
    const Vec3 total = pressure_forces(L.n(), w.real(w.find_real("pressure")) + L.begin,
                                       w.integer(w.find_int("type")) + L.begin, cn, dp * dp, f, scratch_vec_,
                                       fluid_->params().clamp_negative_pressure);
    last_fluid_force_ = total;
    double* ff[3] = {L.fluid_force[0].data(), L.fluid_force[1].data(), L.fluid_force[2].data()};
    const double* cf[3] = {f[0], f[1], f[2]};
    distribute(L.force(), cf, ff, 3);
    if (settings_.keep_fluid_out) keep_fluid_out(L);
  }

  // Fluid centres that the MPS step put inside the PD body go back to its face
  // (transfer.hpp, keep_fluid_outside). The structure is infinitely heavy to this correction,
  // as it is to the MPS collision model: the load goes through the PPE pressure. Giving the PD
  // particle the reaction (-m_f dv / dt) put the impulse of a fluid particle 26 times its mass
  // (dp 6 mm, dx 1.5 mm) on one PD particle and broke bonds at the wave's impact (baffle run of
  // 2026-12-18: damage from 0.1325 s instead of 0.2125 s).
  void keep_fluid_out(Link& L) {
    const pd::Body& b = pd_.bodies()[L.body];
    const ParticleSet& s = b.particles();
    ParticleSet& fl = fluid_->fluid();
    if (s.size() == 0 || fl.size() == 0) return;
    const double dx = b.spacing();
    PdSurface surf;
    surf.x[0] = s.x(), surf.x[1] = s.y(), surf.x[2] = s.z();
    for (int c = 0; c < 3; ++c) surf.v[c] = s.real(b.f_vel, c), surf.g[c] = L.g[c].data();
    surf.surface = L.surface.data();
    surf.n = s.size();
    surf.spacing = dx;
    surf.bounds = s.bounds();
    pd_grid_.build(s.x(), s.y(), s.z(), s.size(), dx, surf.bounds);
    surf.grid = &pd_grid_;
    const int fv = fl.find_real("velocity");
    double* x[3] = {fl.x(), fl.y(), fl.z()};
    double* v[3] = {fl.real(fv, 0), fl.real(fv, 1), fl.real(fv, 2)};
    // Two PD spacings behind a face: a fluid particle moves less than that in one fluid step
    // below 2 dx / dt (6 m/s at dx 1.5 mm, dt 5e-4 s).
    kept_out_ += keep_fluid_outside(surf, 2 * dx, x, v, fl.size(), fluid_->particle_mass(),
                                    fluid_->params().restitution, dt_fluid_step_, nullptr, scratch_i64_,
                                    scratch_vec_);
  }

  // Wetted normals. The normal from the PD family imbalance (structural_normals) sees the
  // structure alone: where a face of it lies against a rigid wall (a plate's side against the
  // tank, a base in the floor) the particles along that edge get the bisector of the wet and
  // the dry face, and the dry face's own wall particles (in the PPE when fluid is near) a
  // normal into the wall. The fluid sees the union of all solids - the MPS walls set: tank
  // walls, obstacles and every structure's particles. Here each wall particle of the link
  // takes the outward normal of that union, -s / |s| with s = sum_j (r_j - r_i) (re / r - 1)
  // over the wall particles within re = 2.01 dp; where |s| is below half of a flat face's
  // (the particle is inside the union: a dry face against a wall), the normal is zero and
  // the particle passes no force. Faces of the structure alone (the plate's top, a baffle's
  // sides, open crack faces) keep their direction to within the lattice's discreteness.
  // A face is wet only where fluid is in front of it: a wall particle with no fluid particle
  // within re on the side its normal points to passes no force either. (The PPE gives a
  // pressure to every wall particle within the Laplacian support, 4.1 dp, of the fluid: the
  // dry underside of a structure thinner than that would otherwise be pushed by the water
  // above it.)
  void wetted_normals(const Link& L, double* const nrm[3]) {
    ParticleSet& w = fluid_->walls();
    const ParticleSet& fl = fluid_->fluid();
    if (L.n() == 0) return;
    const double dp = fluid_->params().dp, re = 2.01 * dp;
    wall_grid_.build(w.x(), w.y(), w.z(), w.size(), re, w.bounds());
    if (fl.size()) fluid_grid_.build(fl.x(), fl.y(), fl.z(), fl.size(), re, fl.bounds());
    const std::int32_t* type = w.integer(w.find_int("type"));
    const double flat = flat_face_imbalance(re, dp);
    const CellGrid& grid = wall_grid_;
    const CellGrid& fgrid = fluid_grid_;
    const bool any_fluid = fl.size() > 0;
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < L.n(); ++k) {
      const std::size_t i = L.begin + k;
      if (type[i] != 1) continue;
      const Vec3 p = w.position(i);
      Vec3 sum{};
      grid.for_each_candidate(p, re, [&](std::uint32_t j) {
        if (j == i) return;
        const Vec3 d = w.position(j) - p;
        const double r = std::sqrt(norm2(d));
        if (r >= re || r <= 0) return;
        sum = sum + d * (re / r - 1);
      });
      const double m = std::sqrt(norm2(sum));
      Vec3 n = m > 0.5 * flat ? sum * (-1.0 / m) : Vec3{};
      if (m > 0.5 * flat) {
        bool wet = false;
        if (any_fluid)
          fgrid.for_each_candidate(p, re, [&](std::uint32_t j) {
            const Vec3 d = fl.position(j) - p;
            if (norm2(d) < re * re && dot(d, n) > 0) wet = true;
          });
        if (!wet) n = Vec3{};
      }
      nrm[0][k] = n.x, nrm[1][k] = n.y, nrm[2][k] = n.z;
    }
  }

  // |s| of wetted_normals for a particle of a flat face of a full lattice.
  static double flat_face_imbalance(double re, double dp) {
    const int m = int(std::ceil(re / dp));
    double s = 0;
    for (int a = -m; a <= m; ++a)
      for (int b = -m; b <= m; ++b)
        for (int c = -m; c < 0; ++c) {
          const double r = dp * std::sqrt(double(a * a + b * b + c * c));
          if (r < re) s += -c * dp * (re / r - 1);
        }
    return s;
  }

  // coupling_force = fluid force (frozen over the sub-steps) + contact forces. The PD step
  // evaluates its forces after the drift, at x + h v+ with v+ = v + h/2 (a - c v): contact is
  // evaluated at that same predicted state (the expressions of PdSolver::kick_drift), at the
  // step's end time, so it does not lag the step.
  void contact_forces(Link& L, double time, double h) {
    pd::Body& b = pd_.bodies()[L.body];
    ParticleSet& s = b.particles();
    const std::size_t np = s.size();
    double* C[3] = {s.real(b.f_coupling, 0), s.real(b.f_coupling, 1), s.real(b.f_coupling, 2)};
    for (int c = 0; c < 3; ++c) std::copy(L.fluid_force[c].begin(), L.fluid_force[c].end(), C[c]);
    if (!settings_.contact.enabled) return;
    for (int c = 0; c < 3; ++c) L.px[c].resize(np), L.pv[c].resize(np);
    {
      const double* X[3] = {s.x(), s.y(), s.z()};
      const double* V[3] = {s.real(b.f_vel, 0), s.real(b.f_vel, 1), s.real(b.f_vel, 2)};
      const double* A[3] = {s.real(b.f_acc, 0), s.real(b.f_acc, 1), s.real(b.f_acc, 2)};
      const double* P[3] = {s.real(b.f_presc, 0), s.real(b.f_presc, 1), s.real(b.f_presc, 2)};
      const std::int32_t* bc = s.integer(b.f_bc);
      const double cd = b.damping();
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < np; ++i)
        for (int c = 0; c < 3; ++c) {
          double v = V[c][i];
          if (bc[i] & (1 << c)) v = P[c][i];
          else v += 0.5 * h * (A[c][i] - cd * v);
          L.pv[c][i] = v;
          L.px[c][i] = X[c][i] + h * v;
        }
    }
    contact::ParticleView pv{L.px[0].data(), L.px[1].data(), L.px[2].data(), L.pv[0].data(), L.pv[1].data(),
                             L.pv[2].data(), np, b.material().density * b.volume(), 0.5 * b.spacing()};
    const contact::ForceView out{C[0], C[1], C[2]};
    for (const auto& ob : settings_.contact.obstacles)
      contact::add_obstacle_contact(pv, ob, time + h, L.law, out, scratch_vec_);
    if (settings_.contact.between_fragments && L.fragments > 1)
      L.pair_contact.add_forces(pv, L.fragment.data(), L.law, out);
  }

  // After the sub-steps: if bonds broke, new fragments, surfaces, maps and ghost walls.
  bool after_fracture(Link& L) {
    pd::Body& b = pd_.bodies()[L.body];
    if (b.broken_bonds() == L.broken_seen) return false;
    L.broken_seen = b.broken_bonds();
    L.fragments = contact::label_fragments(graph(b), L.fragment.data(), scratch_u32_);
    update_anchors(L);
    update_surface(L);
    build_maps(L);
    L.maps_rebuilt = true;
    const double* g[3];
    std::int32_t* type = fluid_->walls().integer(fluid_->walls().find_int("type")) + L.begin;
    return update_structural_types(L.motion, cptr(L.g, g), L.ref_indicator.data(), L.layer.data(),
                                   ghost_threshold(b), type) > 0;
  }

  void structure_to_fluid(Link& L) {
    pd::Body& b = pd_.bodies()[L.body];
    ParticleSet& s = b.particles();
    ParticleSet& w = fluid_->walls();
    const int wv = w.find_real("velocity");
    const double* X[3] = {L.X[0].data(), L.X[1].data(), L.X[2].data()};
    const double* u[3] = {s.real(b.f_disp, 0), s.real(b.f_disp, 1), s.real(b.f_disp, 2)};
    const double* v[3] = {s.real(b.f_vel, 0), s.real(b.f_vel, 1), s.real(b.f_vel, 2)};
    double* x[3] = {w.x() + L.begin, w.y() + L.begin, w.z() + L.begin};
    double* vel[3] = {w.real(wv, 0) + L.begin, w.real(wv, 1) + L.begin, w.real(wv, 2) + L.begin};
    const bool step_mean = settings_.velocity == WallVelocity::step_mean && dt_fluid_step_ > 0;
    const std::size_t n = L.n();
    if (step_mean)
      for (int c = 0; c < 3; ++c) std::copy(x[c], x[c] + n, L.x_before[c].begin());
    move_structural_particles(L.motion, X, u, v, x, vel);
    // The PD velocity at the last sub-step carries the structure's particle-scale vibration
    // (periods of a few PD steps, near the fluid step) into the fluid's divergence term, where it
    // aliases into pressure noise; the displacement over the fluid step is what the fluid must
    // follow. A step whose maps were rebuilt (fracture) may move particles to new owners: there
    // the interpolated velocity stands.
    if (step_mean && !L.maps_rebuilt) {
      const double inv = 1.0 / dt_fluid_step_;
      for (int c = 0; c < 3; ++c) {
        double* xc = x[c];
        double* vc = vel[c];
        const double* xb = L.x_before[c].data();
#pragma omp parallel for schedule(static)
        for (std::int64_t i = 0; i < std::int64_t(n); ++i) vc[i] = (xc[i] - xb[i]) * inv;
      }
    }
    L.maps_rebuilt = false;
  }

  CouplingSettings settings_;
  std::unique_ptr<mps::MpsSolver> fluid_;
  pd::PdSolver pd_;
  double structure_cap_ = -1;  // the structures' available energy when the fluid's guard was armed

  // What the structures could at most give the fluid: their kinetic, strain and contact-spring
  // energy and their potential energy above the domain's lowest point along gravity.
  double structure_available_energy() const {
    const pd::EnergyTotals e = pd_.energies();
    const Vec3 g = fluid_->params().gravity;
    const double phi_min = fluid_->lowest_potential();
    double potential = 0;
    for (const auto& b : pd_.bodies()) {
      const ParticleSet& s = b.particles();
      const double m = b.material().density * b.volume();
      for (std::size_t i = 0; i < s.owned(); ++i) potential += m * (-dot(g, s.position(i)) - phi_min);
    }
    return e.kinetic + e.strain + e.contact_spring + potential;
  }
  std::vector<Link> links_;
  MapBuilder builder_;
  double cfl_ = 0.5, dt_fluid_ = 0, pd_step_ = 0;
  std::size_t map_rebuilds_ = 0;
  Vec3 last_fluid_force_, fluid_force_total_;
  std::vector<Vec3> scratch_vec_;
  CellGrid wall_grid_, fluid_grid_;  // the MPS walls and fluid sets, for wetted_normals
  CellGrid pd_grid_;                 // a structure's current PD positions, for keep_fluid_out
  std::vector<std::int64_t> scratch_i64_;
  std::size_t kept_out_ = 0;
  double dt_fluid_step_ = 0;         // the fluid step being coupled (shorter at the end time)
  std::vector<std::uint32_t> scratch_u32_;
};

}  // namespace

std::unique_ptr<Module> make_fsi_module(const ConfigNode& root, const GlobalSettings& g) {
  return std::make_unique<FsiModule>(root, g);
}

}  // namespace mpspd::coupling
