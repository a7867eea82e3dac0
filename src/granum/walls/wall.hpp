// Rigid walls: an infinite plane, a finite circular plate (disk), the inner surface of a finite
// cylinder, the inner surface of a sphere (a spherical container), and an axis-aligned box
// (expanded into six planes when the case is read).
// A wall is a contact partner of infinite mass and radius (docs/models/walls.md): the same contact law
// applies with R* = R_i and m* = m_i; it has its own material, which may be `rigid`.
//
// Gap g between a sphere (centre x, radius r) and each wall, with n the unit normal from the wall
// surface to the sphere centre (the direction of the repulsive force); overlap delta = -g:
//   plane    (point p, unit normal m into the domain):  g = (x - p).m - r,  n = m
//   disk     (centre c, unit normal m, radius R_d; both faces and the rim):
//            a = (x - c).m, rho = |(x - c) - a m|;  rho <= R_d: g = |a| - r, n = sign(a) m;
//            else q = c + R_d (radial unit), g = |x - q| - r, n = (x - q)/|x - q|
//   cylinder (axis point p, unit axis m, radius R_c, length L; inner surface, open ends):
//            a = (x - p).m in [0, L], rho = |(x - p) - a m|;  g = R_c - rho - r,  n = -(radial unit)
//   sphere   (centre c, radius R_s; inner surface, the grains inside):
//            rho = |x - c|;  g = R_s - rho - r,  n = -(x - c)/rho  (towards the centre); the contact
//            point is c + R_s (x - c)/rho. R* = R_i as for the cylinder (the wall's curvature is
//            neglected: exact for R_s >> R_i, docs/models/walls.md). A grain at the very centre
//            (rho = 0) is R_s - r from every point of the surface and has no contact.
#pragma once
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "granum/core/vec3.hpp"

namespace granum::walls {

enum class WallKind { plane, disk, cylinder, sphere };

// Prescribed motion: the wall translates with velocity v(t).
//   fixed:       v = 0
//   constant:    v = velocity
//   table:       v piecewise linear in time through (times[k], velocities[k]), held at the ends
//   controlled:  v set every step by a controller (servo); the engine leaves it alone
enum class MotionKind { fixed, constant, table, controlled };

struct WallMotion {
  MotionKind kind = MotionKind::fixed;
  Vec3 velocity{};               // constant, and the current value of controlled [m/s]
  std::vector<real_t> times;     // table [s], increasing
  std::vector<Vec3> velocities;  // table [m/s]

  Vec3 velocity_at(real_t t) const {
    switch (kind) {
      case MotionKind::fixed:
        return {};
      case MotionKind::constant:
      case MotionKind::controlled:
        return velocity;
      case MotionKind::table: {
        if (times.empty()) return {};
        if (t <= times.front()) return velocities.front();
        if (t >= times.back()) return velocities.back();
        std::size_t k = 1;
        while (times[k] < t) ++k;
        const real_t f = (t - times[k - 1]) / (times[k] - times[k - 1]);
        return velocities[k - 1] + f * (velocities[k] - velocities[k - 1]);
      }
    }
    return {};
  }
};

struct Wall {
  std::string name;
  WallKind kind = WallKind::plane;
  int material = 0;
  Vec3 point{};          // plane point, disk centre, cylinder axis start, sphere centre [m]
  Vec3 normal{0, 0, 1};  // plane normal into the domain, disk normal, cylinder axis (unit) [-]
  real_t radius = 0;     // disk, cylinder or sphere radius [m]
  real_t length = 0;     // cylinder length along the axis [m]
  WallMotion motion;

  // State, updated by the engine.
  Vec3 velocity{};      // current velocity [m/s]
  Vec3 displacement{};  // total translation since the start [m]
  Vec3 force{};         // total force of the grains on the wall, last step [N]
  Vec3 torque{};        // their torque about `point` [N m]
  int contacts = 0;     // touching grains, last step

  // Gap (>0 apart, <0 overlap) of a sphere and the unit normal from the wall to the sphere.
  real_t gap(const Vec3& x, real_t r, Vec3& n) const {
    constexpr real_t far = std::numeric_limits<real_t>::max();
    switch (kind) {
      case WallKind::plane: {
        n = normal;
        return dot(x - point, normal) - r;
      }
      case WallKind::disk: {
        const Vec3 d = x - point;
        const real_t a = dot(d, normal);
        const Vec3 radial = d - a * normal;
        const real_t rho = norm(radial);
        if (rho <= radius) {
          n = a >= 0 ? normal : -normal;
          return std::fabs(a) - r;
        }
        const Vec3 e = x - (point + radial * (radius / rho));
        const real_t dist = norm(e);
        if (dist == 0) {
          n = normal;
          return -r;
        }
        n = e / dist;
        return dist - r;
      }
      case WallKind::cylinder: {
        const Vec3 d = x - point;
        const real_t a = dot(d, normal);
        if (a < 0 || a > length) {
          n = Vec3{};
          return far;
        }
        const Vec3 radial = d - a * normal;
        const real_t rho = norm(radial);
        if (rho == 0) {
          n = Vec3{};
          return radius - r;
        }
        n = radial * (-1.0 / rho);
        return radius - rho - r;
      }
      case WallKind::sphere: {
        const Vec3 d = x - point;
        const real_t rho = norm(d);
        if (rho == 0) {
          n = Vec3{};
          return radius - r;
        }
        n = d * (-1.0 / rho);
        return radius - rho - r;
      }
    }
    return far;
  }
};

}  // namespace granum::walls
