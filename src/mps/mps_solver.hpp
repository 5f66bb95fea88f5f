#pragma once
// The MPS fluid solver (paper section 2.1) on two particle sets, `fluid` and `walls`,
// independent of the case-file and Module plumbing (mps_module.hpp wraps it).
//
// Coupling hook: wall particles may move. Whoever owns them sets the `walls` positions
// and `velocity` before step(); after step() their `pressure` field holds the PPE
// pressure the fluid exerts on them (extrapolated from the fluid, see scatter_pressure).
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/cell_grid.hpp"
#include "core/particle_set.hpp"
#include "core/timers.hpp"
#include "mps/cloud.hpp"
#include "mps/kernel.hpp"
#include "mps/operators.hpp"
#include "mps/ppe.hpp"
#include "mps/pressure_solver.hpp"

namespace mpspd::mps {

struct MpsParams {
  double dp = 0;                  // initial particle spacing r0 (m)
  double density = 1000;          // kg/m^3
  double viscosity = 8.9e-4;      // dynamic viscosity (Pa s)
  double re_pnd = 2.01;           // support of PND, gradient, divergence, surface check (in dp)
  double re_lap = 4.1;            // support of the Laplacian (in dp)
  double gamma = 0.01;            // weight of the PND term in the mixed PPE source
  double beta = 0.8;              // surface if n* < beta n0
  double alpha = 0.9;             // ... or |F| > alpha |F0|
  double asymmetry_below = std::numeric_limits<double>::infinity();  // ... and n* < asymmetry_below n0
  double compressibility = 0.45e-9;  // 1/Pa, diagonal term rho kappa / dt^2 of the PPE
  double tolerance = 1e-6;        // relative residual of the PPE solve
  int max_iterations = 2000;
  std::string solver = "cg", preconditioner = "twolevel";
  double coarse_cell = 4.0;       // in dp: aggregate (cell) edge of the two-level preconditioner
  int coarse_interval = 1;        // steps between coarse factorisations of the two-level preconditioner
  bool clamp_negative_pressure = true;  // the gradient sees max(p, 0)
  bool difference_gradient = false;     // Koshizuka's p_j - p_min instead of p_j + p_i
  bool portable_loops = false;          // the scalar list loops even where the build has AVX-512 (a check)
  bool wall_wall_coupling = true;       // wall-wall pairs in the PPE Laplacian
  bool wall_divergence_all = false;     // wall rows' div u* also over wall/dummy pairs (else fluid pairs only)
  double collision_distance = 0.5;      // in dp, fluid-fluid pairs; 0 = none
  double wall_collision_distance = -1;  // in dp, fluid-wall pairs; < 0: collision_distance
  double restitution = 0.2;
  bool collide_before_pressure = true;  // the collision model also on (u*, r*), before the PPE
  bool extrapolate_wall_pressure = false;  // walls and dummies: Adami extrapolation from the fluid
  bool stop_on_nonconvergence = false;
  Vec3 gravity{0, 0, -9.81};
  Aabb domain;                    // fluid particles leaving it are removed or stop the run
  bool remove_escaped = true;     // false: RunError
  double energy_guard = 1.0;      // stop when the kinetic energy exceeds this x the energy available (0: off)
  int sort_interval = 20;         // steps between reorderings of the fluid by cell
  double skin = 0.7;              // Verlet skin of the neighbour lists (in dp; docs/performance.md)
};

/// Totals since the start of the run (restored on restart).
struct MpsTotals {
  std::int64_t steps = 0;
  std::int64_t ppe_iterations = 0;
  std::int64_t ppe_nonconverged = 0;
  std::int64_t removed = 0;
  std::int64_t collisions = 0;
  std::int64_t list_builds = 0;
  double ppe_residual_max = 0;
  int last_iterations = 0;
  double last_residual = 0;
  std::int64_t last_unknowns = 0;
  std::int64_t last_nonzeros = 0;  // off-diagonal entries + diagonal of the last PPE matrix
  std::int64_t preconditioner_builds = 0;  // solves that set the preconditioner up from their matrix
};

/// Support of the wall-pressure extrapolation, in dp: every wall or dummy particle within
/// 2.01 dp of a fluid particle has fluid particles within this radius.
constexpr double kExtrapolationRadius = 2.6;

class MpsSolver {
 public:
  explicit MpsSolver(const MpsParams& params);

  ParticleSet& fluid() { return fluid_; }
  ParticleSet& walls() { return walls_; }
  const ParticleSet& fluid() const { return fluid_; }
  const ParticleSet& walls() const { return walls_; }
  const MpsParams& params() const { return prm_; }
  const LatticeConstants& pnd_constants() const { return kp_; }
  const LatticeConstants& lap_constants() const { return kl_; }
  MpsTotals& totals() { return tot_; }
  PressureSolver& pressure_solver() { return *solver_; }
  const PressureSolver& pressure_solver() const { return *solver_; }
  const MpsTotals& totals() const { return tot_; }

  /// Appends fluid particles at rest.
  void add_fluid(const std::vector<Vec3>& points);
  /// Appends wall particles; layer 1 (next to the fluid) are wall particles in the PPE,
  /// deeper layers dummy particles.
  /// `in_cell_order`: the first walls added, already in the cell order of a grid over their own box
  /// (mps_module.cpp); the list builds then keep their part of a row apart from later walls'.
  void add_walls(const std::vector<Vec3>& points, const std::vector<int>& layer, bool in_cell_order = false);

  /// Derived data from the fields (dummy pressure sources, search box). Call after the
  /// particles are in place and again after a restart loaded the fields.
  void initialize();

  /// One semi-implicit step of length dt.
  void step(double dt, PhaseTimers& timers);

  /// CFL step C dp / v, v = max(fastest fluid particle, sqrt(2 |g| H)) with H the fluid's height.
  double stable_dt(double cfl) const;
  double kinetic_energy() const;
  double potential_energy() const;  // relative to z = 0 along gravity
  /// The most kinetic energy the fluid can have from now on without work done on it: its kinetic
  /// energy plus its potential energy above the domain's lowest point along gravity.
  double available_energy() const;
  /// The lowest potential per unit mass (-g . x) any particle can reach: the domain's lowest
  /// corner along gravity (the tank floor lies inside the domain: a little generous, never tight).
  double lowest_potential() const;
  /// Stops the run (RunError) when the fluid's kinetic energy exceeds `energy_guard` times the
  /// energy available to it when the guard was armed (the first call after construction or a
  /// restart) plus `supplied`, what other bodies could have given it (a coupled structure's energy).
  void check_energy(double time, double supplied = 0);
  double particle_mass() const { return prm_.density * prm_.dp * prm_.dp * prm_.dp; }

 private:
  void gather();
  void ensure_lists(PhaseTimers& timers);
  bool update_wall_grid();  // true if the walls moved (grid rebuilt)
  void update_wall_rows(double radius, bool walls_moved);
  void permute_lists(const std::vector<std::uint32_t>& perm);
  void build_short_view();
  void transpose_fluid_walls(std::size_t nf, std::size_t nw);
  void short_range_pass(double dt);
  void finish_ppe();
  void scatter_pressure(const std::vector<double>& x);
  void remove_escaped();
  void collide(double dt);
  // The fluid-wall collision distance (dp): its own where the case sets one, else the fluid's.
  double wall_collision_distance() const {
    return prm_.wall_collision_distance >= 0 ? prm_.wall_collision_distance : prm_.collision_distance;
  }
  bool collisions_on() const { return prm_.collision_distance > 0 || wall_collision_distance() > 0; }
  bool collide_predicted(double dt);

  MpsParams prm_;
  LatticeConstants kp_, kl_;
  ParticleSet fluid_{"fluid"}, walls_{"walls"};
  int f_vel_, f_p_, f_pnd_, f_surf_;
  int w_vel_, w_p_, w_type_, w_layer_, w_ppe_, w_pnd_;
  std::unique_ptr<PressureSolver> solver_;
  Aabb box_;
  MpsTotals tot_;
  double energy_cap_ = -1;  // available energy when the guard was armed; < 0: not armed
  double removed_kinetic_ = 0;  // kinetic energy of the particles removed since the guard was armed

  // Step buffers (grow to a high-water mark).
  Cloud c_;
  CellGrid grid_, sort_grid_;
  std::vector<std::uint32_t> rows_, row_of_unknown_, ext_rows_;
  std::vector<std::uint8_t> active_;
  NeighborList wide_, narrow_, ext_list_;
  // The short-range pass's view of wide_: the rows without dummies beyond r_pnd + skin.
  NeighborList sr_, wws_;  // wws_: the same view of ww_ (rows of ww_row_), kept with ww_
  std::vector<std::uint32_t> sr_tmp_;
  std::vector<PackedPoint> packed_;  // positions, kinds, velocities (viscosity: r^n; short-range pass: r*)
  bool walls_packed_ = false;           // packed_ holds this step's wall records (the predictor's)
  std::size_t cell_ordered_walls_ = 0;  // walls [0, this) were added in cell order (add_walls)
  std::vector<double> lx_, ly_, lz_, pnd_, fmag_, div_, rhs_, sol_, gx_, gy_, gz_, us_, vs_, ws_;
  std::vector<std::int32_t> unknown_of_point_, src_;
  std::vector<std::uint8_t> dirichlet_, wet_;
  // Per step, per cloud point: a dry wall particle (no fluid within the Laplacian support) is
  // a Neumann neighbour in the PPE, not p = 0 (docs/mps.md, "Walls").
  std::vector<std::uint8_t> neumann_;
  // Cloud positions when narrow_ was built (the last step's r*), and whether narrow_'s indices
  // still name the same points (no sort, removal or re-initialisation since): collide_predicted
  // then reads narrow_ instead of the wide view while no point has moved too far.
  std::vector<double> nref_x_, nref_y_, nref_z_;
  bool narrow_reusable_ = false;
  std::vector<std::uint32_t> narrow_tmp_, ppe_end_;  // per row of wide_: narrow and PPE candidates
  // Per row of wide_: the first PPE candidate above the row's point (rows sorted), and the
  // row's slot in the upper-triangle form of the matrix, ucol/uval[upper_off_[k], ..[k + 1]).
  std::vector<std::uint32_t> ppe_upper_, upper_off_;
  std::vector<std::uint32_t> sr_split_;  // per row of sr_: where in sr_.index its entries past its point begin
  std::vector<double> ppe_diag_, ux_, uy_, uz_;  // ux_..: positions of the unknowns (aggregates)
  std::vector<std::uint32_t> coarse_cells_;
  PpeMatrix a_;
  std::vector<double> xref_, yref_, zref_;  // positions the lists were built at
  bool lists_valid_ = false;
  std::size_t list_n_ = 0, list_nf_ = 0;
  // Parts of the wide lists: fluid-fluid, fluid-wall (wall indices), wall-fluid of the wall
  // rows, and the wall-wall lists of the kWall particles (row ww_row_[w]; wall indices; all of them
  // for static walls, the active ones once walls move: update_wall_rows).
  CellGrid wall_grid_;
  NeighborList ff_, fw_, wf_, ww_;
  std::vector<std::uint32_t> ww_row_;
  std::vector<std::uint32_t> wall_row_, tcount_;  // transpose_fluid_walls: wall -> its row of wf_, counts
  std::vector<double> qx_, qy_, qz_, wxref_, wyref_, wzref_;  // query points; walls at the ww_ search
  bool wall_lists_valid_ = false;
  bool ww_built_ = false, ww_partial_ = false;  // ww_ rows: searched once / only the active rows
  std::vector<std::uint32_t> inv_perm_;
  std::vector<double> perm_tmp_;
};

}  // namespace mpspd::mps
