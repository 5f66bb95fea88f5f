#pragma once
// The link between the two views of a structure: weights w_ia from PD particles a
// (columns) to MPS structural particles i (rows), in compressed rows, and the same
// weights transposed (rows per PD particle) for transfers the other way.
//
//   motion:  u_i = sum_a w_ia u_a,  v_i = sum_a w_ia v_a           (eqs 24-25, 27-28)
//   force:   F_a = sum_i w_ia F_i,  F_i = -P_i dS n_i               (eqs 23, 26)
//
// Every row sums to one, so the force the PD particles receive adds up to the force
// the fluid applies (to round-off) whatever the weights. Both directions are
// gathers over fixed-order rows: no atomics, the same bits for any thread count.
//
// Weights are built once in the reference configuration (Lagrangian: they follow
// the material), and again only when bonds break, because a row may use only PD
// particles on the MPS particle's side of a crack (see docs/coupling.md):
//   - PtoP (dp = dx): each MPS particle takes its PD twin at the same lattice point;
//   - Shepard: w_ia = W_ia / sum_a W_ia, W the Wendland kernel of radius r_ei;
//   - linear: Shepard weights with a first-order correction (moving least squares
//     with a linear basis) so that any affine field, rigid rotations included, is
//     reproduced exactly: w_ia = s_ia (1 + d_i . M_i^+ (X_a - Xbar_i)), s the Shepard
//     weights, Xbar_i = sum s X_a, d_i = X_i - Xbar_i, M_i = sum s (X_a - Xbar)(X_a - Xbar)^T
//     (pseudo-inverse: directions the support does not span fall back to Shepard).
#include <cstdint>
#include <vector>

#include "contact/fragments.hpp"
#include "core/cell_grid.hpp"
#include "core/neighbor_list.hpp"

namespace mpspd::coupling {

struct InterfaceMap {
  std::size_t n_rows = 0, n_cols = 0;  // MPS structural particles, PD particles
  std::vector<std::uint32_t> row_start, col;
  std::vector<double> weight;
  // Transpose: the entries of PD particle a are [col_start[a], col_start[a+1]), in row order.
  std::vector<std::uint32_t> col_start, row;
  std::vector<double> col_weight;
  // Rows that found no eligible PD particle within r_ei: spread over the anchored particles of
  // their side instead, or their owner alone.
  std::size_t fallback_rows = 0;
  std::size_t dropped_rows = 0;  // rows left empty: no anchored PD particle within r_ei (MapOptions)

  std::size_t entries() const { return col.size(); }
  /// Fills the transpose from the rows (stable: the same order for any thread count).
  void build_transpose();
  std::size_t memory_bytes() const;
};

enum class Interpolation { shepard, linear };

/// PD particles as the maps see them.
struct PdPoints {
  const double *x0 = nullptr, *y0 = nullptr, *z0 = nullptr;  // reference positions
  std::size_t n = 0;
  contact::BondGraph bonds;                // offset null: no crack-side test
  const std::uint8_t* eligible = nullptr;  // null: every PD particle may take part
  const std::uint8_t* anchored = nullptr;  // null: every PD particle is anchored (mark_anchored)
  PointCloud cloud() const { return {x0, y0, z0, n}; }
};

struct MapOptions {
  double radius = 0;  // r_ei (m)
  Interpolation interpolation = Interpolation::linear;
  // A row with no anchored PD particle within r_ei stays empty (the force map: the fluid's load
  // on debris it cannot resolve is dropped, counted in dropped_rows) instead of taking its
  // owner alone (the motion map: the MPS particle follows the debris).
  bool drop_unanchored = false;
};

/// Anchored PD particles: those that can carry an MPS particle's load. A particle is not
/// anchored if its fragment has fewer than `min_fragment` particles ((dp/dx)^3: smaller than
/// one MPS particle, which stands for a fluid cell of dp^3) or if it keeps fewer than
/// `min_bonds` intact bonds (hanging by a thread: the load of an MPS particle, (dp/dx)^2 times
/// its own face's, tears its last bonds, and the explicit exchange with a fluid cell many
/// times heavier than it feeds back: the MPS particle follows it, the fluid's pressure on it
/// grows, and it is thrown out at tens of m/s). `fragment`: labels from
/// contact::label_fragments; `size_scratch` is resized, not shrunk. Returns the number of
/// particles that are not anchored.
std::size_t mark_anchored(const contact::BondGraph& bonds, const std::int32_t* fragment, std::size_t min_fragment,
                          std::uint32_t min_bonds, std::vector<std::uint32_t>& size_scratch,
                          std::vector<std::uint8_t>& anchored);

/// Intact bonds of the corner particle of a cubic lattice whose horizon is `m` spacings (28 at
/// m = 3.015): the fewest an unbroken body on a lattice has.
std::uint32_t lattice_corner_bonds(double m);

class MapBuilder {
 public:
  /// Nearest PD particle of each MPS point (reference positions; ties go to the lower
  /// index). The owner decides the crack side of an MPS particle.
  void find_owners(const PointCloud& mps, const PointCloud& pd, std::vector<std::int32_t>& owner);

  /// Kernel map with radius r_ei. A PD particle a enters row i if it is eligible, anchored,
  /// within r_ei, and on the side of the owner o = owner[i]: a == o, or a and o are joined by
  /// an intact bond, or by two intact bonds through a third particle. A row with no such
  /// particle (counted in fallback_rows) takes the anchored particles of its side within r_ei
  /// whether eligible or not (the force map: a row over a broken region whose surface flags
  /// miss it spreads its load instead of putting it on one particle), else its owner with
  /// weight 1 - unless the owner is not anchored and options.drop_unanchored is set: then the
  /// row stays empty (dropped_rows).
  void build(const PointCloud& mps, const PdPoints& pd, const std::int32_t* owner, const MapOptions& options,
             InterfaceMap& out);

  /// Owners after fracture. Each MPS point whose nearest PD particle (`nearest`, from
  /// find_owners) is not anchored takes the nearest anchored PD particle within `radius`
  /// (reference positions), or keeps `nearest` if there is none. A fragment smaller than an
  /// MPS particle, or a particle hanging by a few bonds, would otherwise take that particle's
  /// whole -P dp^2 n (a lone PD particle at dp/dx = 4: 16 times its own face's load). Returns
  /// the number of points whose entry in `owner` changed.
  std::size_t own_by_anchored(const PointCloud& mps, const PointCloud& pd, const std::int32_t* nearest,
                              const std::uint8_t* anchored, double radius, std::vector<std::int32_t>& owner);

  /// Point-to-point map: each MPS point takes the PD particle within `tolerance` of it.
  /// Throws InputError if one has none (PtoP needs dp = dx and one lattice).
  void point_to_point(const PointCloud& mps, const PointCloud& pd, double tolerance, InterfaceMap& out);

 private:
  enum class RowKind { regular, fallback, dropped };
  std::size_t row_candidates(std::size_t i, const PointCloud& mps, const PdPoints& pd, std::int32_t owner,
                             const MapOptions& options, std::int32_t* stamp, std::uint32_t* dst,
                             RowKind* kind) const;
  CellGrid grid_;
  std::vector<std::int32_t> stamps_;  // per thread, one entry per PD particle
};

}  // namespace mpspd::coupling
