#pragma once
// Scalar type and a small 3-vector: the value types every module shares.

#include <cmath>
#include <cstdint>

namespace mixsph {

// Precision of the particle fields, chosen at configure time (MIXSPH_DOUBLE). Float is the
// default: it halves the memory traffic of the neighbour loops, and the per-phase volume
// error it adds is far below the 1e-4 the transport correction is held to (docs/performance.md).
#ifdef MIXSPH_DOUBLE
using Real = double;
#else
using Real = float;
#endif

// Particle indices are 32-bit: they halve the size of the neighbour list.
using Index = std::uint32_t;

template <class T>
struct Vec3T {
  T x{0}, y{0}, z{0};

  constexpr Vec3T() = default;
  constexpr Vec3T(T x_, T y_, T z_) : x(x_), y(y_), z(z_) {}
  template <class U>
  constexpr explicit Vec3T(const Vec3T<U>& o) : x(T(o.x)), y(T(o.y)), z(T(o.z)) {}
  constexpr bool operator==(const Vec3T&) const = default;

  constexpr T& operator[](int d) { return d == 0 ? x : (d == 1 ? y : z); }
  constexpr T operator[](int d) const { return d == 0 ? x : (d == 1 ? y : z); }

  constexpr Vec3T& operator+=(const Vec3T& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  constexpr Vec3T& operator-=(const Vec3T& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  constexpr Vec3T& operator*=(T s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
  constexpr Vec3T& operator/=(T s) {
    x /= s;
    y /= s;
    z /= s;
    return *this;
  }
};

template <class T>
constexpr Vec3T<T> operator+(Vec3T<T> a, const Vec3T<T>& b) {
  return a += b;
}
template <class T>
constexpr Vec3T<T> operator-(Vec3T<T> a, const Vec3T<T>& b) {
  return a -= b;
}
template <class T>
constexpr Vec3T<T> operator-(const Vec3T<T>& a) {
  return {-a.x, -a.y, -a.z};
}
template <class T>
constexpr Vec3T<T> operator*(Vec3T<T> a, T s) {
  return a *= s;
}
template <class T>
constexpr Vec3T<T> operator*(T s, Vec3T<T> a) {
  return a *= s;
}
template <class T>
constexpr Vec3T<T> operator/(Vec3T<T> a, T s) {
  return a /= s;
}
template <class T>
constexpr T dot(const Vec3T<T>& a, const Vec3T<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
constexpr T squaredNorm(const Vec3T<T>& a) {
  return dot(a, a);
}
template <class T>
T norm(const Vec3T<T>& a) {
  return std::sqrt(dot(a, a));
}
template <class T>
constexpr Vec3T<T> cross(const Vec3T<T>& a, const Vec3T<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
constexpr Vec3T<T> cwiseMin(const Vec3T<T>& a, const Vec3T<T>& b) {
  return {a.x < b.x ? a.x : b.x, a.y < b.y ? a.y : b.y, a.z < b.z ? a.z : b.z};
}
template <class T>
constexpr Vec3T<T> cwiseMax(const Vec3T<T>& a, const Vec3T<T>& b) {
  return {a.x > b.x ? a.x : b.x, a.y > b.y ? a.y : b.y, a.z > b.z ? a.z : b.z};
}
template <class T>
bool isFinite(const Vec3T<T>& a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}

using Vec3 = Vec3T<Real>;
using Vec3d = Vec3T<double>;

}  // namespace mixsph
