// What the runner lends a lab test (protocol/lab_test.hpp): the run, the view of every rank's
// grains, plate moves, the case, the output folder, events, warnings and servos.
#include "granum/app/runner.hpp"

namespace granum::app {

protocol::LabContext Runner::lab_context() {
  return protocol::LabContext{*b_.sim,
                              [this]() -> const sim::Simulation& { return view(); },
                              [this](int w, const Vec3& shift) {
                                walls::Wall& wall = b_.sim->walls()[static_cast<std::size_t>(w)];
                                wall.point = wall.point + shift;
                                wall.displacement = wall.displacement + shift;
                                b_.sim->invalidate_neighbors();
                                view_.reset();  // the replica's walls are the old ones
                              },
                              c_,
                              b_,
                              st_,
                              o_.out,
                              [this](const std::string& k, const std::string& m) { event(k, m); },
                              [this](const std::string& m) { warn(m); },
                              [this](int w, const ServoSpec& sv) {
                                MotionSpec m;
                                m.motion.kind = walls::MotionKind::controlled;
                                m.servo = sv;
                                set_motion(w, m);
                              }};
}

}  // namespace granum::app
