#include "core/particle_set.hpp"

#include <algorithm>
#include <limits>
#include <omp.h>
#include <stdexcept>

namespace mpspd {

ParticleSet::ParticleSet(std::string name) : name_(std::move(name)) {
  pos_ = add_real("position", 3, kFieldCheckpoint);  // VTU writes positions as points, not as a field
  id_ = add_int("id");
}

void ParticleSet::resize(std::size_t n) {
  for (auto& f : reals_)
    for (auto& c : f.comp) c.resize(n, 0.0);
  for (auto& f : ints_) f.data.resize(n, 0);
  if (n > n_) {
    auto* ids = ints_[id_].data.data();
    for (std::size_t i = n_; i < n; ++i) ids[i] = next_id_++;
  }
  n_ = n;
  n_owned_ = n;
}

std::size_t ParticleSet::append(const Vec3& p) {
  const std::size_t i = n_;
  resize(n_ + 1);
  set_position(i, p);
  return i;
}

int ParticleSet::add_real(const std::string& name, int ncomp, unsigned flags) {
  if (int f = find_real(name); f >= 0) {
    if (reals_[f].ncomp != ncomp) throw std::logic_error("field '" + name + "' registered with two shapes");
    return f;
  }
  RealField f{name, ncomp, flags, {}};
  f.comp.assign(ncomp, std::vector<double>(n_, 0.0));
  reals_.push_back(std::move(f));
  return static_cast<int>(reals_.size()) - 1;
}

int ParticleSet::add_int(const std::string& name, unsigned flags) {
  if (int f = find_int(name); f >= 0) return f;
  ints_.push_back(IntField{name, flags, std::vector<std::int32_t>(n_, 0)});
  return static_cast<int>(ints_.size()) - 1;
}

int ParticleSet::find_real(const std::string& name) const {
  for (std::size_t i = 0; i < reals_.size(); ++i)
    if (reals_[i].name == name) return static_cast<int>(i);
  return -1;
}

int ParticleSet::find_int(const std::string& name) const {
  for (std::size_t i = 0; i < ints_.size(); ++i)
    if (ints_[i].name == name) return static_cast<int>(i);
  return -1;
}

void ParticleSet::permute(const std::vector<std::uint32_t>& perm) {
  // One task per component array, spread over the threads: a single parallel region
  // instead of a barrier per array. Each thread gathers into its own scratch buffer and
  // swaps it with the array, so the buffers are reused and nothing is allocated once
  // they have reached the set's size.
  const std::size_t n = n_;
  std::vector<std::vector<double>*>& reals = task_reals_;
  reals.clear();
  for (auto& f : reals_)
    for (auto& c : f.comp) reals.push_back(&c);
  std::vector<std::vector<std::int32_t>*>& ints = task_ints_;
  ints.clear();
  for (auto& f : ints_) ints.push_back(&f.data);
  const int nthreads = omp_get_max_threads();
  if (int(scratch_real_.size()) < nthreads) scratch_real_.resize(nthreads), scratch_int_.resize(nthreads);
  const std::size_t ntasks = reals.size() + ints.size();
#pragma omp parallel
  {
    const int t = omp_get_thread_num();
#pragma omp for schedule(dynamic, 1)
    for (std::size_t k = 0; k < ntasks; ++k) {
      if (k < reals.size()) {
        std::vector<double>& src = *reals[k];
        std::vector<double>& dst = scratch_real_[t];
        dst.resize(n);
        for (std::size_t i = 0; i < n; ++i) dst[i] = src[perm[i]];
        src.swap(dst);
      } else {
        std::vector<std::int32_t>& src = *ints[k - reals.size()];
        std::vector<std::int32_t>& dst = scratch_int_[t];
        dst.resize(n);
        for (std::size_t i = 0; i < n; ++i) dst[i] = src[perm[i]];
        src.swap(dst);
      }
    }
  }
}

std::size_t ParticleSet::compact(const std::vector<std::uint8_t>& keep) {
  std::size_t m = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    if (!keep[i]) continue;
    if (m != i) {
      for (auto& f : reals_)
        for (auto& c : f.comp) c[m] = c[i];
      for (auto& f : ints_) f.data[m] = f.data[i];
    }
    ++m;
  }
  const std::size_t removed = n_ - m;
  for (auto& f : reals_)
    for (auto& c : f.comp) c.resize(m);
  for (auto& f : ints_) f.data.resize(m);
  n_ = n_owned_ = m;
  return removed;
}

Aabb ParticleSet::bounds() const {
  if (n_owned_ == 0) return {};
  constexpr double inf = std::numeric_limits<double>::infinity();
  Vec3 lo{inf, inf, inf}, hi{-inf, -inf, -inf};
  for (std::size_t i = 0; i < n_owned_; ++i) {
    const Vec3 p = position(i);
    lo = cwise_min(lo, p);
    hi = cwise_max(hi, p);
  }
  return {lo, hi};
}

std::size_t ParticleSet::memory_bytes() const {
  std::size_t b = 0;
  for (const auto& f : reals_)
    for (const auto& c : f.comp) b += c.capacity() * sizeof(double);
  for (const auto& f : ints_) b += f.data.capacity() * sizeof(std::int32_t);
  return b;
}

}  // namespace mpspd
