#include "pd/pd_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "core/error.hpp"
#include "pd/lattice_sums.hpp"
#include "core/reduce.hpp"
#include "pd/simd8.hpp"

namespace mpspd::pd {

namespace {
inline double influence(double L, double inv_d2) {
  const double w = 1 - L * L * inv_d2;
  return w * w;
}
}  // namespace

Body& PdSolver::add_body(Body body) {
  bodies_.push_back(std::move(body));
  return bodies_.back();
}

void PdSolver::initialize(double time) {
  time_ = time;
  for (auto& b : bodies_) {
    const std::size_t n = b.set_.size();
    if (b.family_.particles() != n) b.build_bonds();
    // The displacement is not in checkpoints (positions are): a restart must not leave it at
    // zero until the first step - a coupling moves the fluid's structural particles by it.
    {
      auto& s = b.set_;
      double* X[3] = {s.x(), s.y(), s.z()};
      double* U[3] = {s.real(b.f_disp, 0), s.real(b.f_disp, 1), s.real(b.f_disp, 2)};
      const double* X0[3] = {s.real(b.f_initial, 0), s.real(b.f_initial, 1), s.real(b.f_initial, 2)};
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) U[c][i] = X[c][i] - X0[c][i];
    }
    b.weighted_volume_.assign(n, 0);
    b.coef_a_.assign(n, 0);
    for (auto& g : b.shape_g_) g.assign(n, 0);
    for (auto& h : b.shape_h_) h.assign(n, 0);
    b.dev_volume_.assign(n, 0);
    b.iso_.assign(n, 0);
    b.row_plain_.assign(n, 0);
    b.coef_p_.assign(n, 0);
    b.coef_m_.assign(n, 0);
    b.strain_energy_.assign(n, 0);
    b.released_.assign(n, 0);
    b.changed_.assign(n, 0);
    b.fx_.assign(n, 0);
    b.fy_.assign(n, 0);
    b.fz_.assign(n, 0);
    for (auto& d : b.contact_damp_) d.assign(b.contacts_.empty() ? 0 : n, 0);
    const LatticeSums ls = lattice_sums(b.spacing_, b.horizon_);
    b.bb_micromodulus_ = 18 * b.material_.bulk_modulus() / ls.length;
    if (b.model_ == Model::osb) b.deviatoric_scale_ = deviatoric_scale(b);
    refresh_bond_data(b, true);
    if (b.model_ == Model::osb) build_groups(b);
    // A restart (load_state recorded the initial energy) continues with the checkpoint's
    // acceleration: the forces that depend on velocity (Kelvin-Voigt and contact dashpots) saw the
    // half-step velocities when it was computed, and recomputed from the full-step ones here they
    // would differ, and the restarted run with them.
    const bool restarting = b.energy_.initial_recorded;
    std::vector<double> kept;
    if (restarting)
      for (int c = 0; c < 3; ++c) kept.insert(kept.end(), b.set_.real(b.f_acc, c), b.set_.real(b.f_acc, c) + n);
    compute_forces(b);
    if (restarting)
      for (int c = 0; c < 3; ++c) std::copy(kept.begin() + c * n, kept.begin() + (c + 1) * n, b.set_.real(b.f_acc, c));
    if (!b.energy_.initial_recorded) {  // a restart keeps the value of the original start
      const EnergyTotals e = energies(b);
      b.energy_.initial = e.kinetic + e.strain + e.gravitational;
      b.energy_.initial_recorded = true;
    }
  }
}

void PdSolver::refresh_bond_data(Body& b, bool all) {
  const std::size_t n = b.set_.size();
  const auto& fam = b.family_;
  const double V = b.volume_, inv_d2 = 1 / (b.horizon_ * b.horizon_);
  double* damage = b.set_.real(b.f_damage);
  double* released = b.released_.data();
  double* m = b.weighted_volume_.data();
  std::uint8_t* changed = b.changed_.data();
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    if (!all && !changed[a]) continue;
    changed[a] = 0;
    std::uint32_t kept = 0;
    double ma = 0;
    for (std::uint32_t k = fam.offset[a]; k < fam.offset[a + 1]; ++k) {
      const double L = b.ref_length(a, k);
      kept += fam.intact[k];
      ma += influence(L, inv_d2) * L * L * V;  // m_a over the family as built, broken bonds included
    }
    const std::uint32_t total = fam.offset[a + 1] - fam.offset[a];
    damage[a] = total ? 1.0 - double(kept) / total : 0.0;
    m[a] = ma;
    released[a] = 0;
    if (b.model_ == Model::osb) dilatation_tensor(b, a);
  }
  if (b.model_ == Model::osb && all) plain_rows(b);
}

// A row takes the plain force loop where its particle and every neighbour are iso
// (a neighbour's tensors change when its bonds break: all rows again, before the force sweep).
void PdSolver::plain_rows(Body& b) {
  const std::size_t n = b.set_.size();
  const auto& fam = b.family_;
  const std::uint8_t* iso = b.iso_.data();
  std::uint8_t* row_plain = b.row_plain_.data();
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    std::uint8_t r = iso[a];
    for (std::uint32_t k = fam.offset[a]; k < fam.offset[a + 1]; ++k) r &= iso[fam.neighbor[k]];
    row_plain[a] = r;
  }
}

// Groups of 8 consecutive particles a..a+7 for the OSB sweeps (osb_kernels.cpp): their rows,
// written as index offsets d = neighbour - particle, are merged into one sorted pattern with a
// lane mask per entry, so that entry u is the neighbour a + l + d_u of every lane l in its mask
// and each load is one contiguous 8-wide load. In a lattice line the 8 patterns are the same
// (interior, faces parallel to the line) or nearly so (near the faces across it): the merged
// pattern is little longer than a row. Each lane meets its bonds in its row's order (both sorted
// by neighbour index). A pattern more than twice the longest row (scattered points) leaves the
// particles to the row-by-row loops. Greedy from the first particle; a group counts only while
// all its bonds are intact (the sweep dissolves it when one breaks). A function of the bonds and
// flags alone, so a restart rebuilds the same items.
void PdSolver::build_groups(Body& b) {
  const std::size_t n = b.set_.owned();
  const auto& f = b.family_;
  auto& items = b.items_;
  items.clear();
  b.union_offset_.clear();
  b.union_d_.clear();
  b.union_mask_.clear();
  items.reserve(n);
  b.union_offset_.reserve(n + 1);
  std::vector<std::int64_t> d;
  std::size_t a = 0;
  while (a < n) {
    b.union_offset_.push_back(std::uint32_t(b.union_d_.size()));
    bool cand = a + 8 <= n;
    std::uint32_t longest = 0;
    if (cand) {
      d.clear();
      for (std::size_t l = 0; l < 8; ++l) {
        longest = std::max(longest, f.offset[a + l + 1] - f.offset[a + l]);
        for (std::uint32_t k = f.offset[a + l]; k < f.offset[a + l + 1]; ++k)
          d.push_back(std::int64_t(f.neighbor[k]) - std::int64_t(a + l));
      }
      std::sort(d.begin(), d.end());
      d.erase(std::unique(d.begin(), d.end()), d.end());
      cand = d.size() <= 2 * std::size_t(longest);
    }
    if (!cand) {
      items.push_back(std::uint32_t(a));
      ++a;
      continue;
    }
    std::uint32_t next[8];
    for (std::size_t l = 0; l < 8; ++l) next[l] = f.offset[a + l];
    bool whole = true;
    for (const std::int64_t du : d) {
      std::uint8_t mask = 0;
      for (std::size_t l = 0; l < 8; ++l)
        if (next[l] < f.offset[a + l + 1] && std::int64_t(f.neighbor[next[l]]) - std::int64_t(a + l) == du) {
          whole = whole && f.intact[next[l]] != 0;
          mask = std::uint8_t(mask | (1u << l));
          ++next[l];
        }
      b.union_d_.push_back(std::int32_t(du));
      b.union_mask_.push_back(mask);
    }
    items.push_back(std::uint32_t(a) | kItemCandidate | (whole ? kItemGroup : 0u));
    a += 8;
  }
  b.union_offset_.push_back(std::uint32_t(b.union_d_.size()));
  items.shrink_to_fit();
  b.union_offset_.shrink_to_fit();
  b.union_d_.shrink_to_fit();
  b.union_mask_.shrink_to_fit();
}

void PdSolver::compute_forces(Body& b) {
  new_breaks_ = 0;
  if (b.model_ == Model::osb) {
    break_and_dilate_osb(b);
    if (new_breaks_) plain_rows(b);
    force_osb(b);
  } else {
    force_bb(b);
  }
  if (b.kv_time_ > 0) b.kv_power_ = kelvin_voigt(b);
  if (new_breaks_) {
    b.broken_ += new_breaks_;
    b.energy_.fracture += ordered_sum(b.set_.size(), scratch_, [&](std::size_t i) { return b.released_[i]; });
    refresh_bond_data(b, false);
  }
  external_and_acceleration(b);
}

// Kelvin-Voigt bond dashpots: on each intact bond a force tau c (ds/dt) V^2 along the current
// bond direction e, with ds/dt = e . (v_j - v_a) / |xi| the bond's stretch rate and c the
// bond-based micromodulus of the body's bulk modulus: the stress tau times the (bond-based)
// elastic stress of the strain rate. A rigid motion stretches no bond and is not damped; a
// mode of frequency w is damped with the ratio ~ tau w / 2 (stiffness-proportional, Rayleigh
// beta = tau), so the particle-scale modes are, the bending of a whole structure hardly.
// Central and antisymmetric: momentum and angular momentum are kept. Velocities are those of
// the half step (kick_drift); returns the dissipated power sum over bonds tau c ds/dt^2 |xi| V^2.
double PdSolver::kelvin_voigt(Body& b) {
  const std::size_t n = b.set_.owned();
  auto& s = b.set_;
  const auto& fam = b.family_;
  const std::uint32_t* off = fam.offset.data();
  const std::uint32_t* nbr = fam.neighbor.data();
  const std::uint8_t* intact = fam.intact.data();
  const double *x = s.x(), *y = s.y(), *z = s.z();
  const double *vx = s.real(b.f_vel, 0), *vy = s.real(b.f_vel, 1), *vz = s.real(b.f_vel, 2);
  double *fx = b.fx_.data(), *fy = b.fy_.data(), *fz = b.fz_.data();
  const double k = b.kv_time_ * b.bb_micromodulus_ * b.volume_ * b.volume_;
  // Each bond is in both particles' lists: half the sum of the rows is the dissipation.
  return 0.5 * ordered_sum(n, scratch_, [&](std::size_t a) {
    double sx = 0, sy = 0, sz = 0, p = 0;
    for (std::uint32_t q = off[a]; q < off[a + 1]; ++q) {
      if (!intact[q]) continue;
      const std::uint32_t j = nbr[q];
      const double dx = x[j] - x[a], dy = y[j] - y[a], dz = z[j] - z[a];
      const double l = std::sqrt(dx * dx + dy * dy + dz * dz);
      if (!(l > 0)) continue;
      const double ex = dx / l, ey = dy / l, ez = dz / l, L = b.ref_length(a, q);
      const double rate = (ex * (vx[j] - vx[a]) + ey * (vy[j] - vy[a]) + ez * (vz[j] - vz[a])) / L;
      const double f = k * rate;
      sx += f * ex, sy += f * ey, sz += f * ez;
      p += f * rate * L;
    }
    fx[a] += sx, fy[a] += sy, fz[a] += sz;
    return p;
  });
}

// Bond-based model (one sweep): f = c s Y/|Y| per bond, micromodulus c from the
// discrete lattice (W = 9 K s^2 / 2 in isotropic stretch); a bond breaks for ever
// at s >= s0, releasing its energy c s^2 |xi| / 4 V_a V_b on each side.
void PdSolver::force_bb(Body& b) {
  const std::size_t n = b.set_.owned();
  auto& fam = b.family_;
  const std::uint32_t* off = fam.offset.data();
  const std::uint32_t* nbr = fam.neighbor.data();
  std::uint8_t* intact = fam.intact.data();
  const Coordinates c = b.coordinates();
  const auto& [x, y, z, x0, y0, z0] = c;
  double* fx = b.fx_.data();
  double* fy = b.fy_.data();
  double* fz = b.fz_.data();
  double* W = b.strain_energy_.data();
  double* released = b.released_.data();
  const double cm = b.bb_micromodulus_, V = b.volume_, s0 = b.s0_;
  std::uint64_t breaks = 0;
  // Blocks of 8 bonds (simd8.hpp); |xi| from the reference positions (the float length
  // would leave a residual stretch of 1e-8).
  auto bond_sums = [&](std::size_t a, double& sx, double& sy, double& sz, double& energy) {
    using namespace simd;
    const Centre o = splat_centre(c, a);
    const V8 cv = splat(cm), s0v = splat(s0);
    const std::uint32_t begin = off[a], end = off[a + 1];
    V8 vx = zero(), vy = zero(), vz = zero(), ve = zero();
    int would_break = 0;
    for (std::uint32_t k = begin; k < end; k += 8) {
      const Mask m = first(std::min(8u, end - k));
      const I8 j = load_index(m, nbr + k);
      const Mask ok = nonzero(m, intact + k);
      const Bonds q = gather_bonds(m, j, c, o);
      const V8 L = q.L, st = (q.l - L) / L;
      would_break += count(ge(ok, st, s0v));
      const V8 f = cv * st / q.l;
      vx = add(vx, ok, f * q.dx), vy = add(vy, ok, f * q.dy), vz = add(vz, ok, f * q.dz);
      ve = add(ve, ok, st * st * L);
    }
    sx = sum(vx), sy = sum(vy), sz = sum(vz), energy = sum(ve);
    return would_break > 0;
  };
#pragma omp parallel for schedule(static) reduction(+ : breaks)
  for (std::size_t a = 0; a < n; ++a) {
    double sx, sy, sz, energy;
    if (bond_sums(a, sx, sy, sz, energy)) {  // rare: break, book the energy, sum again
      for (std::uint32_t k = off[a]; k < off[a + 1]; ++k) {
        const std::uint32_t j = nbr[k];
        const double L = simd::bond_length(x0[j] - x0[a], y0[j] - y0[a], z0[j] - z0[a]);
        const double s = (simd::bond_length(x[j] - x[a], y[j] - y[a], z[j] - z[a]) - L) / L;
        if (intact[k] && s >= s0) {
          intact[k] = 0;
          ++breaks;
          released[a] += 0.25 * cm * s * s * L * V * V;
        }
      }
      b.changed_[a] = 1;
      bond_sums(a, sx, sy, sz, energy);
    }
    fx[a] = sx * V * V;
    fy[a] = sy * V * V;
    fz[a] = sz * V * V;
    W[a] = 0.25 * cm * energy * V * V;
  }
  new_breaks_ += breaks;
}

// External forces (applied loads, coupling, rigid contacts), reactions of the
// prescribed components, and accelerations.
void PdSolver::external_and_acceleration(Body& b) {
  const std::size_t n = b.set_.owned();
  auto& s = b.set_;
  double* F[3] = {s.real(b.f_force, 0), s.real(b.f_force, 1), s.real(b.f_force, 2)};
  double* A[3] = {s.real(b.f_acc, 0), s.real(b.f_acc, 1), s.real(b.f_acc, 2)};
  const double* G[3] = {s.real(b.f_applied, 0), s.real(b.f_applied, 1), s.real(b.f_applied, 2)};
  const double* C[3] = {s.real(b.f_coupling, 0), s.real(b.f_coupling, 1), s.real(b.f_coupling, 2)};
  const double* I[3] = {b.fx_.data(), b.fy_.data(), b.fz_.data()};
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) F[c][i] = G[c][i] + C[c][i];

  // Rigid contacts (supports, loading points): spring-dashpot on the half-step velocity.
  const double radius = b.spacing_ / 2;  // a particle's cube face lies dx/2 from its centre
  const double mass = b.material_.density * b.volume_;
  if (!b.contacts_.empty()) {
    double* D[3] = {b.contact_damp_[0].data(), b.contact_damp_[1].data(), b.contact_damp_[2].data()};
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) D[0][i] = D[1][i] = D[2][i] = 0;
    for (auto& rc : b.contacts_)
      apply_rigid_contact(rc, s, b.f_vel, mass, radius, time_, F, D, scratch_contact_);
  }

  const std::int32_t* bc = s.integer(b.f_bc);
  const Vec3 g = gravity_;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      if (bc[i] & (1 << c)) {
        F[c][i] = -(I[c][i] + mass * g[c]);  // the reaction that keeps the prescribed motion
        A[c][i] = 0;
      } else {
        A[c][i] = (I[c][i] + F[c][i]) / mass + g[c];
      }
    }
}

// Velocity Verlet with viscous damping -c v treated semi-implicitly:
//   v+ = v + dt/2 (a - c v),  x += dt v+,  forces,  v = (v+ + dt/2 a) / (1 + c dt/2).
// The work of the external forces is the trapezoid sum of F . dx over the step.
namespace {
// Sum of v^2 over the velocity components not held by a boundary condition: the
// damping force does work only on those (the damping energy of a half step).
double free_speed_squared(std::size_t n, double* const Vv[3], const std::int32_t* bc, std::vector<double>& scratch) {
  return ordered_sum(n, scratch, [&](std::size_t i) {
    double v2 = 0;
    for (int c = 0; c < 3; ++c)
      if (!(bc[i] & (1 << c))) v2 += Vv[c][i] * Vv[c][i];
    return v2;
  });
}
}  // namespace

void PdSolver::kick_drift(Body& b, double dt) {
  const std::size_t n = b.set_.owned();
  auto& s = b.set_;
  double* X[3] = {s.x(), s.y(), s.z()};
  double* U[3] = {s.real(b.f_disp, 0), s.real(b.f_disp, 1), s.real(b.f_disp, 2)};
  double* Vv[3] = {s.real(b.f_vel, 0), s.real(b.f_vel, 1), s.real(b.f_vel, 2)};
  const double* X0[3] = {s.real(b.f_initial, 0), s.real(b.f_initial, 1), s.real(b.f_initial, 2)};
  const double* A[3] = {s.real(b.f_acc, 0), s.real(b.f_acc, 1), s.real(b.f_acc, 2)};
  const double* F[3] = {s.real(b.f_force, 0), s.real(b.f_force, 1), s.real(b.f_force, 2)};
  const double* P[3] = {s.real(b.f_presc, 0), s.real(b.f_presc, 1), s.real(b.f_presc, 2)};
  const std::int32_t* bc = s.integer(b.f_bc);
  const double cd = b.damping_, mass = b.material_.density * b.volume_;
  double damp = 0;
  const double work = ordered_sum(n, scratch_, [&](std::size_t i) {
    double w = 0;
    for (int c = 0; c < 3; ++c) {
      double v = Vv[c][i];
      if (bc[i] & (1 << c)) {
        v = P[c][i];
      } else {
        v += 0.5 * dt * (A[c][i] - cd * v);
      }
      Vv[c][i] = v;
      X[c][i] += dt * v;
      U[c][i] = X[c][i] - X0[c][i];
      w += F[c][i] * v;
    }
    return w;
  });
  if (cd > 0) damp = free_speed_squared(n, Vv, bc, scratch_);
  b.energy_.external_work += 0.5 * dt * work;
  b.energy_.damping += 0.5 * dt * cd * mass * damp;
  contact_dissipation_half(b, dt);  // last evaluation's dashpot force, v of the half step
}

// Half a step of the rigid contacts' dissipation, -dt/2 sum D . (v - V_shape): the same
// trapezoid as the external work (kick_drift: D_n . v_n+1/2; kick: D_n+1 . v_n+1/2), so the
// dissipation is the exact work of the dashpot part of the force in the scheme.
void PdSolver::contact_dissipation_half(Body& b, double dt) {
  if (b.contacts_.empty()) return;
  const auto& s = b.set_;
  const double* Vv[3] = {s.real(b.f_vel, 0), s.real(b.f_vel, 1), s.real(b.f_vel, 2)};
  const double* D[3] = {b.contact_damp_[0].data(), b.contact_damp_[1].data(), b.contact_damp_[2].data()};
  double power = ordered_sum(s.owned(), scratch_, [&](std::size_t i) {
    return D[0][i] * Vv[0][i] + D[1][i] * Vv[1][i] + D[2][i] * Vv[2][i];
  });
  for (const auto& rc : b.contacts_) power -= dot(rc.damping_force, rc.velocity_at(time_));  // time of that evaluation
  b.energy_.contact_dissipation -= 0.5 * dt * power;
}

void PdSolver::kick(Body& b, double dt) {
  contact_dissipation_half(b, dt);  // this evaluation's dashpot force, v of the half step
  const std::size_t n = b.set_.owned();
  auto& s = b.set_;
  double* Vv[3] = {s.real(b.f_vel, 0), s.real(b.f_vel, 1), s.real(b.f_vel, 2)};
  const double* A[3] = {s.real(b.f_acc, 0), s.real(b.f_acc, 1), s.real(b.f_acc, 2)};
  const double* F[3] = {s.real(b.f_force, 0), s.real(b.f_force, 1), s.real(b.f_force, 2)};
  const std::int32_t* bc = s.integer(b.f_bc);
  const double cd = b.damping_, mass = b.material_.density * b.volume_;
  const double implicit = 1 / (1 + 0.5 * dt * cd);
  double damp = 0;
  const double work = ordered_sum(n, scratch_, [&](std::size_t i) {
    double w = 0;
    for (int c = 0; c < 3; ++c) {
      w += F[c][i] * Vv[c][i];  // v of the half step: the drift's velocity
      if (!(bc[i] & (1 << c))) Vv[c][i] = (Vv[c][i] + 0.5 * dt * A[c][i]) * implicit;
    }
    return w;
  });
  if (cd > 0) damp = free_speed_squared(n, Vv, bc, scratch_);
  b.energy_.external_work += 0.5 * dt * work;
  b.energy_.damping += 0.5 * dt * cd * mass * damp;
}

void PdSolver::step(double dt, PhaseTimers* timers) {
  {
    auto t = timers ? std::optional<PhaseTimers::Scope>(std::in_place, *timers, "pd.update") : std::nullopt;
    for (auto& b : bodies_) kick_drift(b, dt);
  }
  time_ += dt;
  {
    auto t = timers ? std::optional<PhaseTimers::Scope>(std::in_place, *timers, "pd.force") : std::nullopt;
    for (auto& b : bodies_) compute_forces(b);
  }
  for (auto& b : bodies_) b.energy_.damping += dt * b.kv_power_;  // Kelvin-Voigt dashpots (0 when off)
  {
    auto t = timers ? std::optional<PhaseTimers::Scope>(std::in_place, *timers, "pd.update") : std::nullopt;
    for (auto& b : bodies_) kick(b, dt);
  }
}

double PdSolver::stable_dt(const Body& b) {
  const LatticeSums ls = lattice_sums(b.spacing_, b.horizon_);
  // The bond-based bound of Silling and Askari; for the state-based model, with the
  // micromodulus of the bond-based solid that has the same P-wave modulus (M = 1.8 K
  // at nu = 1/4), so that both models are bounded by their fastest wave.
  const double K_eq = b.model_ == Model::bb ? b.material_.bulk_modulus() : b.material_.p_wave_modulus() / 1.8;
  const double c = 18 * K_eq / ls.length;
  const double h = std::sqrt(2 * b.material_.density / (c * ls.inv_length));
  if (!(b.kv_time_ > 0)) return h;
  // Kelvin-Voigt dashpots: the fastest mode (w = 2 / h) has the damping ratio zeta = tau w / 2,
  // and the explicit scheme is stable to h (sqrt(1 + zeta^2) - zeta) (Belytschko et al.,
  // Nonlinear finite elements, 6.3).
  const double zeta = b.kv_time_ / h;
  return h * (std::sqrt(1 + zeta * zeta) - zeta);
}

double PdSolver::stable_dt() const {
  double dt = std::numeric_limits<double>::infinity();
  for (const auto& b : bodies_) dt = std::min(dt, stable_dt(b));
  return dt;
}

EnergyTotals PdSolver::energies(const Body& b) const {
  EnergyTotals e;
  const auto& s = b.set_;
  const std::size_t n = s.owned();
  const double mass = b.material_.density * b.volume_;
  const double* V[3] = {s.real(b.f_vel, 0), s.real(b.f_vel, 1), s.real(b.f_vel, 2)};
  const double* U[3] = {s.real(b.f_disp, 0), s.real(b.f_disp, 1), s.real(b.f_disp, 2)};
  const Vec3 g = gravity_;
  e.kinetic = 0.5 * mass * ordered_sum(n, scratch_c_, [&](std::size_t i) {
    return V[0][i] * V[0][i] + V[1][i] * V[1][i] + V[2][i] * V[2][i];
  });
  e.gravitational = -mass * ordered_sum(n, scratch_c_, [&](std::size_t i) {
    return g.x * U[0][i] + g.y * U[1][i] + g.z * U[2][i];
  });
  e.strain = ordered_sum(n, scratch_c_, [&](std::size_t i) { return b.strain_energy_[i]; });
  e.external_work = b.energy_.external_work;
  e.fracture = b.energy_.fracture;
  e.damping = b.energy_.damping;
  e.initial = b.energy_.initial;
  for (const auto& rc : b.contacts_) e.contact_spring += rc.spring_energy;
  e.contact_dissipation = b.energy_.contact_dissipation;
  return e;
}

EnergyTotals PdSolver::energies() const {
  EnergyTotals t;
  for (const auto& b : bodies_) {
    const EnergyTotals e = energies(b);
    t.external_work += e.external_work, t.kinetic += e.kinetic, t.gravitational += e.gravitational;
    t.strain += e.strain, t.fracture += e.fracture, t.damping += e.damping, t.initial += e.initial;
    t.contact_spring += e.contact_spring, t.contact_dissipation += e.contact_dissipation;
  }
  return t;
}

void PdSolver::compute_surface(Body& b, double threshold) {
  auto& s = b.set_;
  const int f_surf = s.add_int("surface", kFieldOutput);
  const int f_norm = s.add_real("normal", 3, kFieldOutput);
  const std::size_t n = s.owned();
  const auto& fam = b.family_;
  const double* X0[3] = {s.real(b.f_initial, 0), s.real(b.f_initial, 1), s.real(b.f_initial, 2)};
  std::int32_t* surf = s.integer(f_surf);
  double* N[3] = {s.real(f_norm, 0), s.real(f_norm, 1), s.real(f_norm, 2)};
  const double V = b.volume_, h = b.horizon_;
  // The sum is normalised by the family volume of a full interior family, so
  // threshold is a fraction of the horizon: about 0.25 delta on a flat face.
  const double full = lattice_sums(b.spacing_, h).bonds * V;
#pragma omp parallel for schedule(static)
  for (std::size_t a = 0; a < n; ++a) {
    Vec3 sum;
    for (std::uint32_t k = fam.offset[a]; k < fam.offset[a + 1]; ++k) {
      if (!fam.intact[k]) continue;
      const std::uint32_t j = fam.neighbor[k];
      sum += Vec3{X0[0][j] - X0[0][a], X0[1][j] - X0[1][a], X0[2][j] - X0[2][a]} * V;
    }
    const Vec3 nrm = normalized(-sum);
    surf[a] = norm(sum) / full > threshold * h ? 1 : 0;
    N[0][a] = nrm.x, N[1][a] = nrm.y, N[2][a] = nrm.z;
  }
}

}  // namespace mpspd::pd
