#pragma once
// MPS particle operators (paper eqs 4-7, 10) on the rows of a Cloud, d = 3.
// Row k is the cloud point rows[k]; its neighbours are list[start[k], start[k+1]).
// Entries beyond the support give w = 0, so a list built with a larger radius is fine.
// Each function writes out[k] for every row k (OpenMP over rows, no shared writes).
#include <cstdint>
#include <cstring>
#include <vector>

#include "mps/cloud.hpp"
#include "mps/kernel.hpp"

namespace mpspd::mps {

constexpr int kDim = 3;
/// `count` (the rows to compute, from row 0) defaults to all rows of the list.
constexpr std::size_t kAllRows = std::size_t(-1);

/// n_i = sum_j w(r_ij).
void number_density(const Cloud& c, const std::uint32_t* rows, const NeighborList& list, double re, double* out,
                    std::size_t count = kAllRows);

/// |F_i| with F_i = d/n0 sum_j r_ij / |r_ij| w (asymmetry of the neighbourhood, eq 10).
void asymmetry(const Cloud& c, const std::uint32_t* rows, const NeighborList& list, const LatticeConstants& k,
               double* out, std::size_t count = kAllRows);

/// <div U>_i = d/n0 sum_j (U_j - U_i).r_ij / r^2 w for the field (ux, uy, uz) on the cloud.
void divergence(const Cloud& c, const std::uint32_t* rows, const NeighborList& list, const LatticeConstants& k,
                const double* ux, const double* uy, const double* uz, double* out,
                std::size_t count = kAllRows);

/// <grad phi>_i = d/n0 sum_j (phi_j + phi_i) r_ij / r^2 w (momentum-conserving form, eq 4),
/// or with `difference` Koshizuka's d/n0 sum_j (phi_j - min_k phi_k) r_ij / r^2 w (the
/// minimum over i and its neighbours), which repels as strongly but conserves less.
void gradient(const Cloud& c, const std::uint32_t* rows, const NeighborList& list, const LatticeConstants& k,
              const double* phi, double* gx, double* gy, double* gz, std::size_t count = kAllRows,
              bool difference = false);

/// <lap phi>_i = 2d/(n0 lambda) sum_j (phi_j - phi_i) w (eq 6).
void laplacian(const Cloud& c, const std::uint32_t* rows, const NeighborList& list, const LatticeConstants& k,
               const double* phi, double* out, std::size_t count = kAllRows);

/// Four doubles in one SIMD register where the target has them (the GCC/Clang vector
/// extension: two halves without AVX; portable, no intrinsics).
using Double4 = double __attribute__((vector_size(32)));
inline Double4 load4(const double* p) {
  Double4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

/// A point's position, kind and a vector field's value there, in one cache line: {x, y, z,
/// kind}, {ux, uy, uz, 0} (the list loops read a neighbour's values from one record).
struct alignas(64) PackedPoint {
  double pos[4];
  double vel[4];
};

/// Records of the first `count` cloud points with the field (ux, uy, uz): the points after them
/// keep their records (all are packed where `out` has not the cloud's size; reuse it).
void pack_points(const Cloud& c, const double* ux, const double* uy, const double* uz,
                 std::vector<PackedPoint>& out, std::size_t count = kAllRows);

/// The Laplacian of a vector field (ux, uy, uz), one pass over the lists.
void vector_laplacian(const std::uint32_t* rows, const NeighborList& list, const LatticeConstants& k,
                      const PackedPoint* points, double* lx, double* ly, double* lz, std::size_t count = kAllRows,
                      bool portable = false);
/// (`portable`: the loop of builds without AVX-512; it sums in another order, the same to rounding.)
/// The same with the records packed here (tests; the solver keeps its records between steps).
void vector_laplacian(const Cloud& c, const std::uint32_t* rows, const NeighborList& list,
                      const LatticeConstants& k, const double* ux, const double* uy, const double* uz, double* lx,
                      double* ly, double* lz, std::size_t count = kAllRows);

}  // namespace mpspd::mps
