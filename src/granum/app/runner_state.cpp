#include "granum/app/runner_state.hpp"

#include "granum/app/byte_codec.hpp"

namespace granum::app {

namespace {

constexpr std::uint32_t kMagic = 0x47525334;  // "GRS4"

using Out = ByteWriter;
using In = ByteReader;

}  // namespace

std::vector<std::uint8_t> encode(const RunnerState& s) {
  Out o;
  o.u64(kMagic);
  o.u64(s.stage);
  o.u64(s.stage_started);
  o.f64(s.stage_t0);
  o.f64(s.held_since);
  o.i64(s.stage_step0);
  o.u64(s.wall_disp0.size());
  for (const auto& v : s.wall_disp0) o.vec(v);
  o.i64(s.series_next);
  o.i64(s.vtk_next);
  o.i64(s.last_series_step);
  o.i64(s.last_vtk_step);
  o.u64(s.vtk_times.size());
  for (double t : s.vtk_times) o.f64(t);
  o.i64(s.checkpoints);
  o.f64(s.dt);
  o.f64(s.dt_rayleigh);
  o.f64(s.wall_seconds);
  o.i64(s.segments);
  o.u64(s.stages.size());
  for (const auto& r : s.stages) {
    o.str(r.name);
    o.f64(r.t_start);
    o.f64(r.t_end);
    o.i64(r.step_start);
    o.i64(r.step_end);
    o.str(r.end_reason);
  }
  o.str(s.out_dir);
  o.u64(s.pours.size());
  for (const auto& p : s.pours) {
    o.u64(p.source);
    o.u64(p.remaining.size());
    for (double d : p.remaining) o.f64(d);
    o.u64(p.counter);
    o.i64(p.inserted);
    o.i64(p.drawn);
    o.f64(p.t0);
    o.i64(p.next_batch);
  }
  o.i64(s.removed);
  o.f64(s.removed_volume);
  o.f64(s.removed_mass);
  o.u64(s.lab_state.size());
  for (const auto& l : s.lab_state) {
    o.u64(l.size());
    o.b.insert(o.b.end(), l.begin(), l.end());
  }
  o.u64(s.track_ids.size());
  for (const auto& t : s.track_ids) {
    o.u64(t.size());
    for (auto id : t) o.i64(id);
  }
  o.u64(s.track_picked.size());
  for (auto b : s.track_picked) o.u64(b);
  o.u64(s.servo_from.size());
  for (double v : s.servo_from) o.f64(v);
  o.u64(s.servo_t0.size());
  for (double v : s.servo_t0) o.f64(v);
  return o.b;
}

RunnerState decode_runner_state(const std::vector<std::uint8_t>& bytes) {
  In in{bytes};
  if (in.u64() != kMagic) throw FileFormatError("the checkpoint's runner state is not from this version of granum");
  RunnerState s;
  s.stage = static_cast<std::uint32_t>(in.u64());
  s.stage_started = in.u64() != 0;
  s.stage_t0 = in.f64();
  s.held_since = in.f64();
  s.stage_step0 = in.i64();
  s.wall_disp0.resize(in.count(24));
  for (auto& v : s.wall_disp0) v = in.vec();
  s.series_next = in.i64();
  s.vtk_next = in.i64();
  s.last_series_step = in.i64();
  s.last_vtk_step = in.i64();
  s.vtk_times.resize(in.count(8));
  for (auto& t : s.vtk_times) t = in.f64();
  s.checkpoints = in.i64();
  s.dt = in.f64();
  s.dt_rayleigh = in.f64();
  s.wall_seconds = in.f64();
  s.segments = in.i64();
  s.stages.resize(in.count(40));
  for (auto& r : s.stages) {
    r.name = in.str();
    r.t_start = in.f64();
    r.t_end = in.f64();
    r.step_start = in.i64();
    r.step_end = in.i64();
    r.end_reason = in.str();
  }
  s.out_dir = in.str();
  s.pours.resize(in.count(56));
  for (auto& p : s.pours) {
    p.source = static_cast<std::uint32_t>(in.u64());
    p.remaining.resize(in.count(8));
    for (auto& d : p.remaining) d = in.f64();
    p.counter = in.u64();
    p.inserted = in.i64();
    p.drawn = in.i64();
    p.t0 = in.f64();
    p.next_batch = in.i64();
  }
  s.removed = in.i64();
  s.removed_volume = in.f64();
  s.removed_mass = in.f64();
  s.lab_state.resize(in.count(8));
  for (auto& l : s.lab_state) {
    const std::size_t n = in.count(1);
    l.assign(bytes.begin() + static_cast<std::ptrdiff_t>(in.p), bytes.begin() + static_cast<std::ptrdiff_t>(in.p + n));
    in.p += n;
  }
  s.track_ids.resize(in.count(8));
  for (auto& t : s.track_ids) {
    t.resize(in.count(8));
    for (auto& id : t) id = in.i64();
  }
  s.track_picked.resize(in.count(8));
  for (auto& b : s.track_picked) b = static_cast<std::uint8_t>(in.u64());
  s.servo_from.resize(in.count(8));
  for (auto& v : s.servo_from) v = in.f64();
  s.servo_t0.resize(in.count(8));
  for (auto& v : s.servo_t0) v = in.f64();
  in.done();
  return s;
}

}  // namespace granum::app
