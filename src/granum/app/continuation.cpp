#include "granum/app/continuation.hpp"

#include <fmt/format.h>

namespace granum::app {

namespace {

std::string motion_text(const MotionSpec& m) {
  std::string s = fmt::format("{}", static_cast<int>(m.motion.kind));
  s += fmt::format(";v{:.17g},{:.17g},{:.17g}", m.motion.velocity.x, m.motion.velocity.y, m.motion.velocity.z);
  for (std::size_t k = 0; k < m.motion.times.size(); ++k)
    s += fmt::format(";t{:.17g}:{:.17g},{:.17g},{:.17g}", m.motion.times[k], m.motion.velocities[k].x,
                     m.motion.velocities[k].y, m.motion.velocities[k].z);
  if (m.servo)
    s += fmt::format(";servo{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{}", m.servo->pressure, m.servo->area,
                     m.servo->alpha, m.servo->max_speed, m.servo->ramp_time, m.servo->by_force);
  return s;
}

}  // namespace

std::string stage_signature(const StageSpec& s) {
  std::string t = fmt::format("{}|{}|{}|{:.17g}|{}|{}|{:.17g}|{:.17g}|{}|{}|{}|{}", s.name, s.kind,
                              static_cast<int>(s.end), s.value, s.wall, s.component, s.area, s.min_time,
                              s.max_time ? fmt::format("{:.17g}", *s.max_time) : "-", s.check_every, s.poured, s.owner);
  if (s.hold_time > 0) t += fmt::format("|hold{:.17g}", s.hold_time);
  if (s.gravity) t += fmt::format("|g{:.17g},{:.17g},{:.17g}", s.gravity->x, s.gravity->y, s.gravity->z);
  if (s.remove_above) t += fmt::format("|rm{:.17g},{}", *s.remove_above, s.remove_by_top);
  for (const auto& w : s.walls) t += "|" + w.wall + ":" + motion_text(w.motion);
  return t;
}

std::size_t first_changed_stage(const CaseConfig& before, const CaseConfig& now) {
  for (std::size_t k = 0; k < now.stages.size(); ++k)
    if (k >= before.stages.size() || stage_signature(before.stages[k]) != stage_signature(now.stages[k])) return k;
  return now.stages.size();
}

}  // namespace granum::app
