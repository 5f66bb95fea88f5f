#pragma once
// Structure-of-arrays storage for one body's particles.
//
// Every per-particle quantity is a named field registered with the set, so that
// operations that touch all of them (reordering by cell, removal of particles,
// output, checkpoints) cannot forget one. Vector fields keep each component in
// its own contiguous array.
//
// Particles [0, owned()) belong to this process; [owned(), size()) are halo
// copies a future domain decomposition would fill. Physics loops run over the
// owned range and read neighbours from the whole range.
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec3.hpp"

namespace mpspd {

enum FieldFlags : unsigned {
  kFieldOutput = 1u,      // written to the VTU files
  kFieldCheckpoint = 2u,  // saved in checkpoints (state needed to continue a run)
  kFieldDefault = kFieldOutput | kFieldCheckpoint,
};

class ParticleSet {
 public:
  struct RealField {
    std::string name;
    int ncomp = 1;
    unsigned flags = kFieldDefault;
    std::vector<std::vector<double>> comp;
  };
  struct IntField {
    std::string name;
    unsigned flags = kFieldDefault;
    std::vector<std::int32_t> data;
  };

  explicit ParticleSet(std::string name = "");

  const std::string& name() const { return name_; }
  /// Lattice spacing of the body (m): probes and output use it as the particle size.
  double spacing() const { return spacing_; }
  void set_spacing(double dp) { spacing_ = dp; }
  std::size_t size() const { return n_; }
  std::size_t owned() const { return n_owned_; }

  /// Resizes every field; new entries are zero. All particles become owned.
  void resize(std::size_t n);
  /// Appends one particle at p with the next global id; other fields zero.
  std::size_t append(const Vec3& p);

  /// Registers a field (or returns the existing one of that name and shape).
  int add_real(const std::string& name, int ncomp, unsigned flags = kFieldDefault);
  int add_int(const std::string& name, unsigned flags = kFieldDefault);
  int find_real(const std::string& name) const;  // -1 if absent
  int find_int(const std::string& name) const;

  double* real(int field, int comp = 0) { return reals_[field].comp[comp].data(); }
  const double* real(int field, int comp = 0) const { return reals_[field].comp[comp].data(); }
  std::int32_t* integer(int field) { return ints_[field].data.data(); }
  const std::int32_t* integer(int field) const { return ints_[field].data.data(); }
  const RealField& real_field(int field) const { return reals_[field]; }
  const IntField& int_field(int field) const { return ints_[field]; }
  RealField& real_field(int field) { return reals_[field]; }
  IntField& int_field(int field) { return ints_[field]; }
  int real_count() const { return static_cast<int>(reals_.size()); }
  int int_count() const { return static_cast<int>(ints_.size()); }

  // Positions and ids exist in every set.
  double* x() { return real(pos_, 0); }
  double* y() { return real(pos_, 1); }
  double* z() { return real(pos_, 2); }
  const double* x() const { return real(pos_, 0); }
  const double* y() const { return real(pos_, 1); }
  const double* z() const { return real(pos_, 2); }
  Vec3 position(std::size_t i) const { return {x()[i], y()[i], z()[i]}; }
  void set_position(std::size_t i, const Vec3& p) { x()[i] = p.x, y()[i] = p.y, z()[i] = p.z; }
  std::int32_t* id() { return integer(id_); }
  const std::int32_t* id() const { return integer(id_); }
  int position_field() const { return pos_; }

  /// Reorders all fields: new particle i is old particle perm[i]. perm is a permutation of [0, size()).
  void permute(const std::vector<std::uint32_t>& perm);
  /// Removes the particles whose keep[i] is 0, preserving the order of the others.
  std::size_t compact(const std::vector<std::uint8_t>& keep);

  /// The id the next appended particle gets (saved in checkpoints).
  std::int32_t next_id() const { return next_id_; }
  void set_next_id(std::int32_t id) { next_id_ = id; }

  /// Axis-aligned bounds of the owned particles (empty box at the origin if none).
  Aabb bounds() const;
  /// Bytes held by the fields (capacity), for memory estimates.
  std::size_t memory_bytes() const;

 private:
  std::string name_;
  double spacing_ = 0;
  std::size_t n_ = 0, n_owned_ = 0;
  std::int32_t next_id_ = 0;
  std::vector<RealField> reals_;
  std::vector<IntField> ints_;
  int pos_ = -1, id_ = -1;
  // Per-thread gather buffers and task lists of permute(), kept to avoid reallocation.
  std::vector<std::vector<double>> scratch_real_;
  std::vector<std::vector<std::int32_t>> scratch_int_;
  std::vector<std::vector<double>*> task_reals_;
  std::vector<std::vector<std::int32_t>*> task_ints_;
};

}  // namespace mpspd
