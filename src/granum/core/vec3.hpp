// 3-vector of real_t with the small set of operations the physics needs.
#pragma once
#include <cmath>

#include "granum/core/types.hpp"

namespace granum {

struct Vec3 {
  real_t x = 0, y = 0, z = 0;

  constexpr Vec3() = default;
  constexpr Vec3(real_t a, real_t b, real_t c) : x(a), y(b), z(c) {}

  constexpr real_t& operator[](int k) { return k == 0 ? x : (k == 1 ? y : z); }
  constexpr real_t operator[](int k) const { return k == 0 ? x : (k == 1 ? y : z); }

  constexpr Vec3& operator+=(const Vec3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  constexpr Vec3& operator-=(const Vec3& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  constexpr Vec3& operator*=(real_t s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
};

constexpr Vec3 operator+(Vec3 a, const Vec3& b) { return a += b; }
constexpr Vec3 operator-(Vec3 a, const Vec3& b) { return a -= b; }
constexpr Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
constexpr Vec3 operator*(Vec3 a, real_t s) { return a *= s; }
constexpr Vec3 operator*(real_t s, Vec3 a) { return a *= s; }
constexpr Vec3 operator/(const Vec3& a, real_t s) { return {a.x / s, a.y / s, a.z / s}; }
constexpr bool operator==(const Vec3& a, const Vec3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

constexpr real_t dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
constexpr real_t norm2(const Vec3& a) { return dot(a, a); }
inline real_t norm(const Vec3& a) { return std::sqrt(norm2(a)); }
inline bool isfinite(const Vec3& a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }

}  // namespace granum
