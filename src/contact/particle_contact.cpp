#include "contact/particle_contact.hpp"

#include <algorithm>
#include <limits>

namespace mpspd::contact {

bool ParticleContact::needs_rebuild(const ParticleView& p, const std::int32_t* group, double rmax) const {
  if (x0_.size() != p.n || skin_ < skin_factor_ * rmax * (1 - 1e-12)) return true;
  const double limit2 = 0.25 * skin_ * skin_;
  int moved = 0;
#pragma omp parallel for schedule(static) reduction(| : moved)
  for (std::size_t i = 0; i < p.n; ++i) {
    const double dx = p.x[i] - x0_[i], dy = p.y[i] - y0_[i], dz = p.z[i] - z0_[i];
    moved |= int(dx * dx + dy * dy + dz * dz > limit2) | int(group[i] != group0_[i]);
  }
  return moved != 0;
}

void ParticleContact::rebuild(const ParticleView& p, const std::int32_t* group, double rmax) {
  ++rebuilds_;
  const std::size_t n = p.n;
  skin_ = skin_factor_ * rmax;
  x0_.assign(p.x, p.x + n), y0_.assign(p.y, p.y + n), z0_.assign(p.z, p.z + n);
  group0_.assign(group, group + n);
  single_group_ = std::all_of(group, group + n, [&](std::int32_t g) { return g == group[0]; });
  pairs_.start.assign(n + 1, 0);
  pairs_.index.clear();
  if (single_group_ || n == 0) return;

  const double cutoff = 2 * rmax + skin_;
  Aabb box{{p.x[0], p.y[0], p.z[0]}, {p.x[0], p.y[0], p.z[0]}};
  for (std::size_t i = 0; i < n; ++i) {
    box.lo = cwise_min(box.lo, p.position(i));
    box.hi = cwise_max(box.hi, p.position(i));
  }
  grid_.build(p.x, p.y, p.z, n, cutoff, box);
  const PointCloud cloud{p.x, p.y, p.z, n};
  find_neighbors(grid_, cloud, cloud, 0, n, cutoff, true, near_);
  // Keep the candidates of other groups (count, then fill: same lists for any thread count).
  std::uint32_t* count = pairs_.start.data() + 1;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t c = 0;
    for (std::uint32_t k = near_.start[i]; k < near_.start[i + 1]; ++k) c += group[near_.index[k]] != group[i];
    count[i] = c;
  }
  for (std::size_t i = 0; i < n; ++i) pairs_.start[i + 1] += pairs_.start[i];
  pairs_.index.resize(pairs_.start[n]);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t* dst = pairs_.index.data() + pairs_.start[i];
    for (std::uint32_t k = near_.start[i]; k < near_.start[i + 1]; ++k)
      if (group[near_.index[k]] != group[i]) *dst++ = near_.index[k];
  }
}

std::size_t ParticleContact::add_forces(const ParticleView& p, const std::int32_t* group, const ContactLaw& law,
                                        const ForceView& out) {
  if (p.n == 0) return 0;
  double rmax = p.radius;
  if (p.per_radius) rmax = *std::max_element(p.per_radius, p.per_radius + p.n);
  if (needs_rebuild(p, group, rmax)) rebuild(p, group, rmax);
  if (single_group_) return 0;
  const std::size_t n = p.n;
  touching_.resize(n);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 sum;
    std::uint32_t touching = 0;
    for (std::uint32_t k = pairs_.start[i]; k < pairs_.start[i + 1]; ++k) {
      const std::size_t j = pairs_.index[k];
      // Evaluate the pair as (a, b) with a < b and flip the sign for b: the two
      // particles get bitwise opposite forces.
      const std::size_t a = std::min(i, j), b = std::max(i, j);
      const Vec3 d = p.position(a) - p.position(b);
      const double dist = norm(d);
      const double reach = p.radius_of(a) + p.radius_of(b);
      if (dist >= reach || dist == 0) continue;
      const double ma = p.mass_of(a), mb = p.mass_of(b);
      const Vec3 f = contact_force(law, reach - dist, d / dist, p.velocity(a) - p.velocity(b), ma * mb / (ma + mb));
      sum += (i == a) ? f : -f;
      ++touching;
    }
    out.add(i, sum);
    touching_[i] = touching;
  }
  std::size_t total = 0;
  for (std::size_t i = 0; i < n; ++i) total += touching_[i];
  return total / 2;
}

std::size_t ParticleContact::memory_bytes() const {
  return (near_.index.capacity() + near_.start.capacity() + pairs_.index.capacity() + pairs_.start.capacity() +
          group0_.capacity() + touching_.capacity()) * 4 +
         (x0_.capacity() + y0_.capacity() + z0_.capacity()) * 8;
}

}  // namespace mpspd::contact
