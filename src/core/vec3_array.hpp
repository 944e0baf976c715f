#pragma once
// A non-owning view of 3-vectors stored as three separate columns (structure of arrays):
// positions are kept this way so that the neighbour search reads them with contiguous
// vector loads and the neighbour loops gather each component from its own array.

#include <span>
#include <vector>

#include "core/vec3.hpp"

namespace mixsph {

template <class T>  // T = Real (mutable) or const Real
struct Vec3Array {
  T* x = nullptr;
  T* y = nullptr;
  T* z = nullptr;
  Index n = 0;

  Index size() const { return n; }
  bool empty() const { return n == 0; }
  Vec3 operator[](Index i) const { return {x[i], y[i], z[i]}; }
  void set(Index i, const Vec3& v) const {
    x[i] = v.x;
    y[i] = v.y;
    z[i] = v.z;
  }
  operator Vec3Array<const Real>() const { return {x, y, z, n}; }
};

using Vec3ArrayView = Vec3Array<Real>;
using ConstVec3ArrayView = Vec3Array<const Real>;

// Owning columns, for point sets outside the particle store (walls, tests, tools).
class Vec3Columns {
 public:
  Vec3Columns() = default;
  explicit Vec3Columns(std::span<const Vec3> points) {
    for (const Vec3& p : points) push_back(p);
  }
  void push_back(const Vec3& v) {
    x_.push_back(v.x);
    y_.push_back(v.y);
    z_.push_back(v.z);
  }
  void resize(Index n) {
    x_.resize(n);
    y_.resize(n);
    z_.resize(n);
  }
  Index size() const { return Index(x_.size()); }
  Vec3 operator[](Index i) const { return {x_[i], y_[i], z_[i]}; }
  Vec3ArrayView view() { return {x_.data(), y_.data(), z_.data(), size()}; }
  ConstVec3ArrayView view() const { return {x_.data(), y_.data(), z_.data(), size()}; }

 private:
  std::vector<Real> x_, y_, z_;
};

}  // namespace mixsph
