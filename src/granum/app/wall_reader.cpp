// The reader of a [[wall]] and of a wall's motion (also a stage's [stage.walls.NAME]); every key,
// range, unit and default comes from the key tables of wall_keys.cpp.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granum/app/case_keys.hpp"
#include "granum/app/case_parser.hpp"
#include "granum/app/section_readers.hpp"
#include "granum/core/error.hpp"

namespace granum::app::readers {

namespace {

const std::vector<std::string> wall_types{"plane", "disk", "cylinder", "sphere", "box"};

const KeyTable& wall_type_keys(const std::string& type) {
  if (type == "plane") return wall_plane_keys();
  if (type == "disk") return wall_disk_keys();
  if (type == "cylinder") return wall_cylinder_keys();
  if (type == "sphere") return wall_sphere_keys();
  return wall_box_keys();
}

Vec3 unit_normal(const TableReader& r, const char* key) {
  const Vec3 n = r.vec3(key);
  const real_t l = norm(n);
  if (!(l > 0)) r.fail(key, fmt::format("must not be the zero vector; expected a direction [{}]", r.unit_of(key)));
  return n / l;
}

walls::WallMotion read_velocity_table(const TableReader& r) {
  auto t = *r.opt_table("velocity_table", {&wall_velocity_table_keys()});
  const std::string ts = t.unit_of("times"), vs = t.unit_of("velocities");
  walls::WallMotion m;
  m.kind = walls::MotionKind::table;
  const auto* times = t.node("times") ? t.node("times")->as_array() : nullptr;
  const auto* vels = t.node("velocities") ? t.node("velocities")->as_array() : nullptr;
  if (!t.has("times")) t.fail_missing("times", fmt::format("an array of increasing times [{}]", ts));
  if (!t.has("velocities"))
    t.fail_missing("velocities", fmt::format("an array of [vx, vy, vz] [{}], one per time", vs));
  if (!times || times->empty()) t.fail("times", fmt::format("expected a non-empty array of increasing times [{}]", ts));
  if (!vels || vels->size() != times->size())
    t.fail("velocities",
           fmt::format("expected an array of {} velocities [vx, vy, vz] [{}], one per time", times->size(), vs));
  for (std::size_t k = 0; k < times->size(); ++k) {
    const auto tv = as_real(*times->get(k));
    if (!tv || !std::isfinite(*tv)) t.fail("times", fmt::format("element {} is not a finite number [{}]", k + 1, ts));
    if (k > 0 && !(*tv > m.times.back()))
      t.fail("times", fmt::format("must increase strictly (element {} does not)", k + 1));
    m.times.push_back(*tv);
    const auto* va = vels->get(k)->as_array();
    if (!va || va->size() != 3)
      t.fail("velocities", fmt::format("element {} is not an array of 3 numbers [{}]", k + 1, vs));
    Vec3 v;
    for (int a = 0; a < 3; ++a) {
      const auto x = as_real(*va->get(static_cast<std::size_t>(a)));
      if (!x || !std::isfinite(*x))
        t.fail("velocities", fmt::format("element {} is not an array of 3 numbers [{}]", k + 1, vs));
      v[a] = *x;
    }
    m.velocities.push_back(v);
  }
  return m;
}

ServoSpec read_servo(const TableReader& r) {
  auto t = *r.opt_table("servo", {&wall_servo_keys()});
  ServoSpec s;
  s.where = t.here();
  const int f = t.exactly_one({"force", "pressure"});
  if (f == 0) {
    s.pressure = t.number("force");
    s.by_force = true;
    s.area = 1;
    if (t.has("area")) t.fail("area", "applies only to pressure = ...; a force target needs no area");
  } else {
    s.pressure = t.number("pressure");
    s.area = t.opt_number("area").value_or(0);  // 0: resolved by the parser
  }
  s.alpha = t.number_or_default("alpha");
  s.max_speed = t.number("max_speed");
  s.ramp_time = t.number_or_default("ramp_time");
  return s;
}

}  // namespace

std::vector<const KeyTable*> wall_tables() {
  return {&wall_keys(),        &wall_plane_keys(), &wall_disk_keys(),  &wall_cylinder_keys(),
          &wall_sphere_keys(), &wall_box_keys(),   &wall_motion_keys()};
}

// velocity | velocity_table | servo in a wall or a stage's wall entry; none: fixed.
MotionSpec read_motion(const TableReader& r, bool servo_allowed) {
  MotionSpec m;
  m.where = r.here();
  const int which = r.at_most_one(wall_motion_keys().names());
  if (which == 0) {
    m.motion.kind = walls::MotionKind::constant;
    m.motion.velocity = r.vec3("velocity");
  } else if (which == 1) {
    m.motion = read_velocity_table(r);
  } else if (which == 2) {
    if (!servo_allowed) r.fail("servo", "a servo needs a plane or disk wall (it moves along the wall normal)");
    m.servo = read_servo(r);
    m.motion.kind = walls::MotionKind::controlled;
  } else if (which == 3) {
    if (!r.boolean_or("fixed", true))
      r.fail("fixed", "only fixed = true is meaningful; give a velocity to move the wall");
  }
  return m;
}

WallSpec read_wall(const TableReader& all) {
  WallSpec w;
  w.where = all.here();
  w.name = all.string("name");
  if (w.name.empty()) all.fail("name", "expected a non-empty name");
  w.type = all.choice("type", wall_types);
  w.material = all.string("material");
  const KeyTable& own = wall_type_keys(w.type);
  const std::vector<std::string> own_keys = own.names();
  for (const auto& t : wall_types)
    for (const auto& k : wall_type_keys(t).names())
      if (all.has(k) && std::find(own_keys.begin(), own_keys.end(), k) == own_keys.end())
        all.fail(k, fmt::format("does not apply to a {} wall; a {} takes: {}", w.type, w.type, join(own_keys)));
  // the keys of this type, looked up in its own table first
  const TableReader r(all.table(), all.path(), {&own, &wall_keys(), &wall_motion_keys()});
  if (w.type == "box") {
    w.lo = r.vec3("lo");
    w.hi = r.vec3("hi");
    for (int a = 0; a < 3; ++a)
      if (!(w.hi[a] > w.lo[a])) r.fail("hi", fmt::format("must exceed lo along every axis (axis {} is not)", "xyz"[a]));
    w.open = r.string_list("open");
    for (const auto& f : w.open)
      if (std::find(box_faces.begin(), box_faces.end(), f) == box_faces.end()) {
        const std::string near = nearest(f, box_faces);
        r.fail("open", fmt::format("unknown face \"{}\"{}; expected faces among: {}", f,
                                   near.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", near), join(box_faces)));
      }
  } else if (w.type == "sphere") {
    w.point = r.vec3("point");
    w.radius = r.number("radius");
  } else {
    w.point = r.vec3("point");
    w.normal = unit_normal(r, w.type == "cylinder" ? "axis" : "normal");
    if (w.type != "plane") w.radius = r.number("radius");
    if (w.type == "cylinder") w.length = r.number("length");
  }
  w.motion = read_motion(r, w.type == "plane" || w.type == "disk");
  return w;
}

}  // namespace granum::app::readers
