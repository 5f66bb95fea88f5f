#pragma once
// The pressure Poisson equation (paper eq 8) as a sparse symmetric system A p = rhs,
// A = -<lap> over fluid and wall particles (dummy particles take no part: leaving their
// term out is a zero-gradient condition through the wall), Dirichlet p = 0 on the
// free surface, plus a small compressibility term on the diagonal so that a fluid
// cluster with no free-surface particle still gives a regular system.
#include <array>
#include <cstdint>
#include <vector>

#include "mps/cloud.hpp"
#include "mps/kernel.hpp"

namespace mpspd::mps {

/// Two forms of the off-diagonal part, either or both (an empty start / ubegin: that form is
/// absent; has_rows() / has_upper()), both with gaps between rows (a row's capacity is fixed
/// before assembly, so assembly writes in place in one parallel pass):
/// - full rows: row i holds entries [start[i], end[i]) of col/val;
/// - upper triangle only: row i's entries j > i, sorted by column, are [ubegin[i], uend[i]) of
///   ucol/uval. The form the CG reads; assembling it directly saves the CG a copy a solve.
/// Off-diagonal values are float (half the memory traffic of the SpMV; relative precision 6e-8
/// is far below any PPE tolerance), the diagonal is kept apart in double.
struct PpeMatrix {
  std::size_t n = 0;
  std::vector<std::uint32_t> start, end, col;
  std::vector<float> val;
  std::vector<double> diag;
  std::vector<std::uint32_t> ubegin, uend, ucol;
  std::vector<float> uval;
  /// The upper form's columns are ucol16 (not ucol): where every column fits in 16 bits
  /// (n <= 65536), 6 B an entry instead of 8 in the SpMV's stream.
  bool upper16 = false;
  std::vector<std::uint16_t> ucol16;
  std::uint32_t upper_col(std::size_t e) const { return upper16 ? ucol16[e] : ucol[e]; }
  bool has_rows() const { return start.size() == n && end.size() == n; }
  bool has_upper() const { return ubegin.size() == n && uend.size() == n; }
  /// Coarse space of the two-level preconditioner (pressure_solver.hpp): the aggregate of
  /// each unknown, 0 .. n_groups-1 (empty: none). Aggregates numbered so that coupled ones
  /// are close in number (a narrow envelope of the coarse matrix).
  /// group_first[c]: no unknown of aggregate c couples to an aggregate below it (the envelope).
  std::vector<std::uint32_t> group, group_first;
  std::size_t n_groups = 0;
  /// group_key[c]: the cell of aggregate c in the grid group_grid (its cell counts, edge and
  /// origin), so that a solver can tell whether two matrices have the same aggregates.
  std::vector<std::uint64_t> group_key;
  std::array<double, 7> group_grid{};
  std::size_t nonzeros() const;  // off-diagonal entries in use, plus the diagonal
  /// y = A x (from the full rows where present, else from the upper triangle).
  void multiply(const double* x, double* y) const;
  /// The upper-triangle form from the full rows (each row's entries sorted by column; for tests
  /// and callers that assemble full rows), in 16-bit columns if `narrow` and they fit.
  void extract_upper(bool narrow = false);
  /// (A x)_i from the full rows. Four partial sums over the row: a single accumulator made the SpMV wait on
  /// the latency of each add (docs/performance.md, "MPS fluid"); the order is fixed, so the
  /// result does not depend on the thread count.
  double row_times(std::size_t i, const double* x) const {
    const float* v = val.data();
    const std::uint32_t* c = col.data();
    const std::uint32_t b = start[i], e = end[i];
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    std::uint32_t k = b;
    for (; k + 4 <= e; k += 4) {
      s0 += double(v[k]) * x[c[k]];
      s1 += double(v[k + 1]) * x[c[k + 1]];
      s2 += double(v[k + 2]) * x[c[k + 2]];
      s3 += double(v[k + 3]) * x[c[k + 3]];
    }
    for (; k < e; ++k) s0 += double(v[k]) * x[c[k]];
    return diag[i] * x[i] + ((s0 + s1) + (s2 + s3));
  }
};

struct PpeInputs {
  const LatticeConstants* lap = nullptr;     // Laplacian support (4.1 r0)
  const std::uint32_t* rows = nullptr;       // cloud index of each row of `list`
  const NeighborList* list = nullptr;        // wide neighbour lists of the rows
  const std::int32_t* unknown_of_point = nullptr;  // cloud index -> unknown (-1: none)
  double diagonal_shift = 0;                 // rho * compressibility / dt^2 (1/m^2)
  bool wall_wall = false;                    // couple wall particles to each other
};

/// Aggregates of the unknowns for PpeMatrix::group: the cells of edge `edge` of a grid over
/// `box` that hold a point of the unknowns (x, y, z of unknown u), numbered in the order of
/// the cells with the longest side of the box as the slowest index. Unknowns couple only
/// within `reach` (the Laplacian support), which gives group_first from the cell indices.
/// In a box too large for the table of cells, or too wide for the envelope, the edge grows.
void geometric_groups(const double* x, const double* y, const double* z, std::size_t n, const Aabb& box,
                      double edge, double reach, std::vector<std::uint32_t>& cell_scratch, PpeMatrix& a);

/// Assembles A (one row per unknown, in unknown order; unknown u is row row_of_unknown[u]).
void assemble_ppe(const Cloud& c, const PpeInputs& in, const std::vector<std::uint32_t>& row_of_unknown,
                  PpeMatrix& a);

}  // namespace mpspd::mps
