// The runner on several MPI ranks (docs/parallel.md): every rank runs the same stages on its share
// of the grains; what the runner reads of them comes from the replica of all ranks' grains, and
// decisions that one rank takes by its clock or a signal are agreed by all.
#include "granum/app/runner.hpp"
#include "granum/parallel/comm.hpp"

namespace granum::app {

void Runner::share_out() {
  if (!o_.comm || o_.comm->size() <= 1) return;
  b_.sim->set_comm(o_.comm);
}

const sim::Simulation& Runner::view() {
  if (!decomposed()) return *b_.sim;
  if (!view_ || view_revision_ != b_.sim->revision()) {
    view_ = b_.sim->replica();  // collective: every rank asks at the same points
    view_revision_ = b_.sim->revision();
  }
  return *view_;
}

bool Runner::agreed(bool mine) { return decomposed() ? o_.comm->max(mine ? 1.0 : 0.0) > 0 : mine; }

int Runner::agreed(int mine) { return decomposed() ? static_cast<int>(o_.comm->max(static_cast<double>(mine))) : mine; }

std::string Runner::agreed_blow_up(const std::string& mine) {
  if (!decomposed()) return mine;
  const parallel::Bytes b(reinterpret_cast<const std::byte*>(mine.data()),
                          reinterpret_cast<const std::byte*>(mine.data()) + mine.size());
  const std::vector<parallel::Bytes> all = o_.comm->allgather(b);
  for (const parallel::Bytes& m : all) {
    std::string s(reinterpret_cast<const char*>(m.data()), m.size());
    if (s.find(sim::kOtherRankBlewUp) == std::string::npos) return s;
  }
  return mine;
}

}  // namespace granum::app
