#include "granum/parallel/comm.hpp"

#include <algorithm>

namespace granum::parallel {

namespace {
template <class T>
std::vector<T> gather_values(Comm& c, const T& v) {
  Bytes b;
  Writer(b).put(v);
  std::vector<T> out;
  for (const Bytes& m : c.allgather(b)) out.push_back(Reader(m).get<T>());
  return out;
}
}  // namespace

double Comm::max(double v) {
  const auto all = gather_values(*this, v);
  double m = all.front();
  for (double x : all) m = x > m ? x : m;  // in rank order; NaN in rank 0 stays
  return m;
}

double Comm::min(double v) {
  const auto all = gather_values(*this, v);
  double m = all.front();
  for (double x : all) m = x < m ? x : m;
  return m;
}

std::int64_t Comm::sum(std::int64_t v) {
  std::int64_t s = 0;
  for (std::int64_t x : gather_values(*this, v)) s += x;
  return s;
}

std::vector<std::int64_t> Comm::sum(const std::vector<std::int64_t>& v) {
  Bytes b;
  Writer w(b);
  for (std::int64_t x : v) w.put(x);
  std::vector<std::int64_t> s(v.size(), 0);
  for (const Bytes& m : allgather(b)) {
    if (m.size() != b.size()) throw std::logic_error("Comm::sum: vectors of different lengths on the ranks");
    Reader r(m);
    for (auto& x : s) x += r.get<std::int64_t>();
  }
  return s;
}

std::vector<Bytes> SerialComm::exchange(std::vector<Bytes> out) {
  if (out.size() != 1) throw std::logic_error("SerialComm::exchange: one message expected");
  return out;
}

}  // namespace granum::parallel
