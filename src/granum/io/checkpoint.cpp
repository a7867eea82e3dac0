// Checkpoint file, format version 3 (docs/output.md, "Checkpoints"):
//
//   offset  size  field
//        0     8  magic "GRANUMCK"
//        8     4  format version (u32)
//       12     4  number of sections (u32)
//       16     8  payload length in bytes (u64), everything after the 32-byte header
//       24     8  FNV-1a 64-bit hash of bytes [0, 24) followed by the payload
//       32     -  sections: tag (4 ASCII bytes), length (u64), body
//
// All integers little-endian, reals IEEE-754 binary64 stored by bit pattern, so a restart sees
// exactly the bits that were saved. Sections: META (case, overrides, seed, runner state), TIME
// (time, step, dt, gravity, next id), MATS (material names), LAWC (contact law slots), PART
// (grains sorted by id), WALL (walls in case order), PHIS and WHIS (contact histories). Unknown
// sections are skipped, so a later minor addition does not break older readers. Version 2 adds
// LAWX (limit_damping) and THIS (the incremental tangential models' scalars, pairs in PHIS order
// then walls in WHIS order); a version-1 file is read with both at their defaults (off, 0).
// Version 3 adds BOND (the parallel-bond table in row order: ids, stiffnesses, radius,
// strengths, criterion, state, carried force and moments, last normal); a file without it has
// no bonds.
#include "granum/io/checkpoint.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include "granum/core/error.hpp"
#include "granum/io/atomic_file.hpp"

namespace granum::io {

namespace {

constexpr char kMagic[8] = {'G', 'R', 'A', 'N', 'U', 'M', 'C', 'K'};
constexpr std::uint32_t kVersion = 3;
constexpr std::uint32_t kOldestVersion = 1;
constexpr std::size_t kHeader = 32;

std::uint64_t fnv1a(const unsigned char* p, std::size_t n, std::uint64_t h = 0xcbf29ce484222325ULL) {
  for (std::size_t k = 0; k < n; ++k) {
    h ^= p[k];
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::uint64_t checksum(const std::string& file) {
  const auto* b = reinterpret_cast<const unsigned char*>(file.data());
  return fnv1a(b + kHeader, file.size() - kHeader, fnv1a(b, 24));
}

}  // namespace

std::uint64_t fnv1a64(std::string_view bytes) {
  return fnv1a(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
}

namespace {

// ---- encoding -------------------------------------------------------------------------------

class Writer {
 public:
  std::string buf;
  void u8(std::uint8_t v) { buf.push_back(static_cast<char>(v)); }
  void u32(std::uint32_t v) {
    for (int k = 0; k < 4; ++k) buf.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
  }
  void u64(std::uint64_t v) {
    for (int k = 0; k < 8; ++k) buf.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
  }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void vec(const Vec3& v) {
    f64(v.x);
    f64(v.y);
    f64(v.z);
  }
  void str(std::string_view s) {
    u64(s.size());
    buf.append(s);
  }
};

class Reader {
 public:
  Reader(const std::string& data, std::size_t begin, std::size_t end, std::string where)
      : d_(data), pos_(begin), end_(end), where_(std::move(where)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw FileFormatError(where_ + ": " + what + " (at byte " + std::to_string(pos_) + ")");
  }
  std::size_t left() const { return end_ - pos_; }
  std::size_t pos() const { return pos_; }
  bool done() const { return pos_ == end_; }
  void need(std::size_t n) const {
    if (n > left())
      fail("section ends early: " + std::to_string(n) + " bytes needed, " + std::to_string(left()) + " left");
  }
  void skip(std::size_t n) {
    need(n);
    pos_ += n;
  }
  std::uint8_t u8() {
    need(1);
    return static_cast<std::uint8_t>(d_[pos_++]);
  }
  std::uint32_t u32() {
    need(4);
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k)
      v |= static_cast<std::uint32_t>(static_cast<unsigned char>(d_[pos_ + static_cast<std::size_t>(k)])) << (8 * k);
    pos_ += 4;
    return v;
  }
  std::uint64_t u64() {
    need(8);
    std::uint64_t v = 0;
    for (int k = 0; k < 8; ++k)
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(d_[pos_ + static_cast<std::size_t>(k)])) << (8 * k);
    pos_ += 8;
    return v;
  }
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  double f64() { return std::bit_cast<double>(u64()); }
  Vec3 vec() {
    const double a = f64(), b = f64(), c = f64();
    return {a, b, c};
  }
  std::string str() {
    const std::uint64_t n = u64();
    if (n > left()) fail("string length " + std::to_string(n) + " runs past the end of its section");
    std::string s = d_.substr(pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return s;
  }
  // A count of records of at least `record` bytes each, checked against what is left.
  std::size_t count(std::size_t record, const char* what) {
    const std::uint64_t n = u64();
    if (record > 0 && n > left() / record)
      fail(std::string("count of ") + what + " (" + std::to_string(n) + ") does not fit in the section");
    return static_cast<std::size_t>(n);
  }

 private:
  const std::string& d_;
  std::size_t pos_, end_;
  std::string where_;
};

std::uint32_t tag(const char (&t)[5]) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(t[0])) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(t[1])) << 8 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(t[2])) << 16 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(t[3])) << 24;
}

std::string tag_name(std::uint32_t t) {
  std::string s;
  for (int k = 0; k < 4; ++k) {
    const char c = static_cast<char>((t >> (8 * k)) & 0xff);
    s.push_back(c >= 32 && c < 127 ? c : '?');
  }
  return s;
}

void write_history(Writer& w, const contact::ContactHistory& h) {
  w.vec(h.xi);
  w.vec(h.m_roll);
}

contact::ContactHistory read_history(Reader& r) {
  contact::ContactHistory h;
  h.xi = r.vec();
  h.m_roll = r.vec();
  return h;
}

void write_tangential(Writer& w, const contact::TangentialState& t) {
  w.f64(t.a_prev);
  w.f64(t.n_prev);
  w.f64(t.t_star);
  w.f64(t.t_2star);
  w.i32(t.mode);
  w.i32(t.sign);
}

contact::TangentialState read_tangential(Reader& r) {
  contact::TangentialState t;
  t.a_prev = r.f64();
  t.n_prev = r.f64();
  t.t_star = r.f64();
  t.t_2star = r.f64();
  t.mode = r.i32();
  t.sign = r.i32();
  return t;
}

void write_motion(Writer& w, const walls::WallMotion& m) {
  w.u8(static_cast<std::uint8_t>(m.kind));
  w.vec(m.velocity);
  w.u64(m.times.size());
  for (std::size_t k = 0; k < m.times.size(); ++k) {
    w.f64(m.times[k]);
    w.vec(k < m.velocities.size() ? m.velocities[k] : Vec3{});
  }
}

walls::WallMotion read_motion(Reader& r) {
  walls::WallMotion m;
  const std::uint8_t kind = r.u8();
  if (kind > static_cast<std::uint8_t>(walls::MotionKind::controlled))
    r.fail("unknown wall motion kind " + std::to_string(kind));
  m.kind = static_cast<walls::MotionKind>(kind);
  m.velocity = r.vec();
  const std::size_t n = r.count(32, "motion table rows");
  m.times.resize(n);
  m.velocities.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    m.times[k] = r.f64();
    m.velocities[k] = r.vec();
  }
  return m;
}

// ---- the file as a whole ----------------------------------------------------------------------

struct Section {
  std::size_t begin = 0, end = 0;
};

struct Parsed {
  std::string data;
  std::map<std::uint32_t, Section> sections;
  std::string where;
};

Parsed parse_bytes(std::string data, const std::string& name) {
  Parsed p;
  p.where = "checkpoint '" + name + "'";
  p.data = std::move(data);
  const std::string& d = p.data;
  const std::size_t m = std::min<std::size_t>(d.size(), sizeof kMagic);
  if (m == 0) throw FileFormatError(p.where + ": the file is empty; not a granum checkpoint");
  if (std::memcmp(d.data(), kMagic, m) != 0)
    throw FileFormatError(p.where + ": not a granum checkpoint (the file does not start with \"GRANUMCK\")");
  if (d.size() < kHeader)
    throw FileFormatError(p.where + ": truncated: " + std::to_string(d.size()) + " bytes, shorter than the " +
                          std::to_string(kHeader) + "-byte header");
  Reader h(d, 8, kHeader, p.where);
  const std::uint32_t version = h.u32();
  const std::uint32_t nsec = h.u32();
  const std::uint64_t len = h.u64();
  const std::uint64_t sum = h.u64();
  if (version < kOldestVersion || version > kVersion)
    throw FileFormatError(p.where + ": format version " + std::to_string(version) + ", this granum reads versions " +
                          std::to_string(kOldestVersion) + " to " + std::to_string(kVersion));
  if (len != d.size() - kHeader) {
    if (len > d.size() - kHeader)
      throw FileFormatError(p.where + ": truncated: the header announces " + std::to_string(len + kHeader) +
                            " bytes, the file has " + std::to_string(d.size()));
    throw FileFormatError(p.where + ": " + std::to_string(d.size() - kHeader - len) +
                          " unexpected bytes after the end of the data");
  }
  if (checksum(d) != sum) throw FileFormatError(p.where + ": checksum mismatch, the file is corrupt");
  Reader r(d, kHeader, d.size(), p.where);
  for (std::uint32_t s = 0; s < nsec; ++s) {
    const std::uint32_t t = r.u32();
    const std::uint64_t n = r.u64();
    if (n > r.left()) r.fail("section " + tag_name(t) + " runs past the end of the file");
    const std::size_t b = r.pos();
    if (!p.sections.emplace(t, Section{b, b + static_cast<std::size_t>(n)}).second)
      r.fail("section " + tag_name(t) + " appears twice");
    r.skip(static_cast<std::size_t>(n));
  }
  if (!r.done()) r.fail("data after the last section");
  return p;
}

Parsed load(const std::filesystem::path& path) {
  const std::string where = "checkpoint '" + path.string() + "'";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileFormatError(where + ": cannot open the file");
  std::string data(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>{});
  if (in.bad()) throw FileFormatError(where + ": read error");
  return parse_bytes(std::move(data), path.string());
}

Reader section(const Parsed& p, const char (&t)[5]) {
  auto it = p.sections.find(tag(t));
  if (it == p.sections.end()) throw FileFormatError(p.where + ": section " + std::string(t, 4) + " is missing");
  return Reader(p.data, it->second.begin, it->second.end, p.where + ", section " + std::string(t, 4));
}

void finish(Reader& r) {
  if (!r.done()) r.fail("unexpected bytes at the end of the section");
}

CheckpointMeta parse_meta(const Parsed& p) {
  Reader r = section(p, "META");
  CheckpointMeta m;
  m.case_path = r.str();
  m.case_text = r.str();
  const std::size_t n = r.count(8, "overrides");
  for (std::size_t k = 0; k < n; ++k) m.overrides.push_back(r.str());
  m.seed = r.u64();
  const std::string blob = r.str();
  m.runner_state.assign(blob.begin(), blob.end());
  finish(r);
  if (auto it = p.sections.find(tag("INPT")); it != p.sections.end()) {
    Reader ri(p.data, it->second.begin, it->second.end, p.where + ", section INPT");
    const std::size_t nf = ri.count(24, "input files");
    for (std::size_t k = 0; k < nf; ++k) {
      InputFile f;
      f.path = ri.str();
      f.size = ri.u64();
      f.hash = ri.u64();
      m.inputs.push_back(std::move(f));
    }
    finish(ri);
    m.has_inputs = true;
  }
  return m;
}

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const sim::Simulation& sim, const CheckpointMeta& meta) {
  std::vector<std::pair<std::uint32_t, std::string>> secs;
  {
    Writer w;
    w.str(meta.case_path);
    w.str(meta.case_text);
    w.u64(meta.overrides.size());
    for (const auto& o : meta.overrides) w.str(o);
    w.u64(meta.seed);
    w.str(std::string_view(reinterpret_cast<const char*>(meta.runner_state.data()), meta.runner_state.size()));
    secs.emplace_back(tag("META"), std::move(w.buf));
  }
  {
    Writer w;
    w.u64(meta.inputs.size());
    for (const auto& f : meta.inputs) {
      w.str(f.path);
      w.u64(f.size);
      w.u64(f.hash);
    }
    secs.emplace_back(tag("INPT"), std::move(w.buf));
  }
  {
    Writer w;
    w.f64(sim.time());
    w.i64(sim.step_count());
    w.f64(sim.dt());
    w.vec(sim.config().gravity);
    w.i64(sim.particles().next_id());
    secs.emplace_back(tag("TIME"), std::move(w.buf));
  }
  {
    Writer w;
    w.u64(static_cast<std::uint64_t>(sim.materials().size()));
    for (int k = 0; k < sim.materials().size(); ++k) w.str(sim.materials()[k].name);
    secs.emplace_back(tag("MATS"), std::move(w.buf));
  }
  {
    Writer w;
    const auto& law = sim.config().law;
    w.u8(static_cast<std::uint8_t>(law.normal));
    w.u8(static_cast<std::uint8_t>(law.damping));
    w.u8(static_cast<std::uint8_t>(law.tangential));
    w.u8(static_cast<std::uint8_t>(law.rolling));
    secs.emplace_back(tag("LAWC"), std::move(w.buf));
    Writer x;
    x.u8(law.limit_damping ? 1 : 0);
    secs.emplace_back(tag("LAWX"), std::move(x.buf));
  }
  {
    const auto& p = sim.particles();
    Writer w;
    w.u64(p.by_id().size());
    for (index_t s : p.by_id()) {
      const auto k = static_cast<std::size_t>(s);
      w.i64(p.id[k]);
      w.f64(p.radius[k]);
      w.i32(p.material[k]);
      w.vec(p.x[k]);
      w.vec(p.v[k]);
      w.vec(p.omega[k]);
      w.f64(p.q[k].w);
      w.f64(p.q[k].x);
      w.f64(p.q[k].y);
      w.f64(p.q[k].z);
      w.vec(p.force[k]);
      w.vec(p.torque[k]);
      w.i32(p.contacts[k]);
    }
    secs.emplace_back(tag("PART"), std::move(w.buf));
  }
  {
    Writer w;
    w.u64(sim.walls().size());
    for (const auto& wl : sim.walls()) {
      w.str(wl.name);
      w.u8(static_cast<std::uint8_t>(wl.kind));
      w.i32(wl.material);
      w.vec(wl.point);
      w.vec(wl.normal);
      w.f64(wl.radius);
      w.f64(wl.length);
      write_motion(w, wl.motion);
      w.vec(wl.velocity);
      w.vec(wl.displacement);
      w.vec(wl.force);
      w.vec(wl.torque);
      w.i32(wl.contacts);
    }
    secs.emplace_back(tag("WALL"), std::move(w.buf));
  }
  {
    Writer w;
    const auto ph = sim.saved_pair_history();
    w.u64(ph.size());
    for (const auto& h : ph) {
      w.i64(h.a);
      w.i64(h.b);
      write_history(w, h.h);
    }
    secs.emplace_back(tag("PHIS"), std::move(w.buf));
  }
  {
    Writer w;
    const auto wh = sim.saved_wall_history();
    w.u64(wh.size());
    for (const auto& h : wh) {
      w.i64(h.a);
      w.i32(h.w);
      write_history(w, h.h);
    }
    secs.emplace_back(tag("WHIS"), std::move(w.buf));
  }
  {
    Writer w;
    const auto ph = sim.saved_pair_history();
    const auto wh = sim.saved_wall_history();
    w.u64(ph.size() + wh.size());
    for (const auto& h : ph) write_tangential(w, h.h.t);
    for (const auto& h : wh) write_tangential(w, h.h.t);
    secs.emplace_back(tag("THIS"), std::move(w.buf));
  }
  {
    Writer w;
    const sim::BondTable& b = sim.bonds();
    w.u64(b.size());
    for (std::size_t r = 0; r < b.size(); ++r) {
      w.i64(b.id_i[r]);
      w.i64(b.id_j[r]);
      w.f64(b.kn[r]);
      w.f64(b.ks[r]);
      w.f64(b.rb[r]);
      w.f64(b.sigma_c[r]);
      w.f64(b.tau_c[r]);
      w.u8(b.criterion[r]);
      w.u8(b.intact[r]);
      w.u8(b.mode[r]);
      w.i64(b.break_step[r]);
      w.f64(b.load[r].fn);
      w.vec(b.load[r].fs);
      w.f64(b.load[r].mn);
      w.vec(b.load[r].ms);
      w.vec(b.load[r].n);
    }
    secs.emplace_back(tag("BOND"), std::move(w.buf));
  }

  Writer out;
  out.buf.append(kMagic, sizeof kMagic);
  out.u32(kVersion);
  out.u32(static_cast<std::uint32_t>(secs.size()));
  std::size_t len = 0;
  for (const auto& s : secs) len += 12 + s.second.size();
  out.u64(len);
  out.u64(0);  // checksum, filled below
  out.buf.reserve(kHeader + len);
  for (const auto& s : secs) {
    out.u32(s.first);
    out.u64(s.second.size());
    out.buf.append(s.second);
  }
  const std::uint64_t sum = checksum(out.buf);
  for (int k = 0; k < 8; ++k) out.buf[24 + static_cast<std::size_t>(k)] = static_cast<char>((sum >> (8 * k)) & 0xff);
  write_atomically(path, out.buf);
}

CheckpointMeta read_checkpoint_meta(const std::filesystem::path& path) { return parse_meta(load(path)); }

CheckpointMeta read_checkpoint_meta_bytes(const std::string& bytes, const std::string& name) {
  return parse_meta(parse_bytes(bytes, name));
}

namespace {
void restore_parsed(const Parsed& f, sim::Simulation& sim);
}  // namespace

void restore_checkpoint(const std::filesystem::path& path, sim::Simulation& sim) { restore_parsed(load(path), sim); }

void restore_checkpoint_bytes(const std::string& bytes, const std::string& name, sim::Simulation& sim) {
  restore_parsed(parse_bytes(bytes, name), sim);
}

namespace {

void restore_parsed(const Parsed& f, sim::Simulation& sim) {
  parse_meta(f);  // validates the section
  const std::string& where = f.where;
  auto mismatch = [&](const std::string& what) { throw FileFormatError(where + " does not match this case: " + what); };

  // --- TIME
  Reader rt = section(f, "TIME");
  const double time = rt.f64();
  const std::int64_t step = rt.i64();
  const double dt = rt.f64();
  const Vec3 gravity = rt.vec();
  const std::int64_t next_id = rt.i64();
  finish(rt);
  if (!std::isfinite(time) || step < 0 || !(dt > 0) || !std::isfinite(dt) || !isfinite(gravity) || next_id < 0 ||
      next_id > max_ident + 1)
    rt.fail("invalid time, step, time step, gravity or next particle id");

  // --- MATS, LAWC
  Reader rm = section(f, "MATS");
  const std::size_t nm = rm.count(8, "materials");
  if (nm != static_cast<std::size_t>(sim.materials().size()))
    mismatch("the checkpoint has " + std::to_string(nm) + " materials, the case " +
             std::to_string(sim.materials().size()));
  for (std::size_t k = 0; k < nm; ++k) {
    const std::string name = rm.str();
    if (name != sim.materials()[static_cast<int>(k)].name)
      mismatch("material " + std::to_string(k) + " is '" + name + "' in the checkpoint, '" +
               sim.materials()[static_cast<int>(k)].name + "' in the case");
  }
  finish(rm);
  Reader rl = section(f, "LAWC");
  const auto& law = sim.config().law;
  const std::uint8_t ln = rl.u8(), ld = rl.u8(), lt = rl.u8(), lr = rl.u8();
  finish(rl);
  std::uint8_t lx = 0;
  if (f.sections.count(tag("LAWX"))) {
    Reader rx = section(f, "LAWX");
    lx = rx.u8();
    finish(rx);
  }
  if (lx != (law.limit_damping ? 1 : 0)) mismatch("the contact law differs (limit_damping)");
  if (ln != static_cast<std::uint8_t>(law.normal) || ld != static_cast<std::uint8_t>(law.damping) ||
      lt != static_cast<std::uint8_t>(law.tangential) || lr != static_cast<std::uint8_t>(law.rolling))
    mismatch("the contact law differs");

  // --- PART
  Reader rp = section(f, "PART");
  constexpr std::size_t kRec = 8 + 8 + 4 + 9 * 8 + 4 * 8 + 6 * 8 + 4;
  const std::size_t np = rp.count(kRec, "particles");
  struct Grain {
    state::ParticleInit init;
    Quat q;
    Vec3 force, torque;
    int contacts;
  };
  std::vector<Grain> grains(np);
  ident_t prev = -1;
  for (std::size_t k = 0; k < np; ++k) {
    Grain& g = grains[k];
    g.init.id = rp.i64();
    g.init.radius = rp.f64();
    g.init.material = rp.i32();
    g.init.x = rp.vec();
    g.init.v = rp.vec();
    g.init.omega = rp.vec();
    g.q.w = rp.f64();
    g.q.x = rp.f64();
    g.q.y = rp.f64();
    g.q.z = rp.f64();
    g.force = rp.vec();
    g.torque = rp.vec();
    g.contacts = rp.i32();
    if (g.init.id <= prev) rp.fail("particle ids are not increasing (id " + std::to_string(g.init.id) + ")");
    prev = g.init.id;
    if (!(g.init.radius > 0) || !std::isfinite(g.init.radius))
      rp.fail("particle " + std::to_string(g.init.id) + " has an invalid radius");
    if (g.init.material < 0 || static_cast<std::size_t>(g.init.material) >= nm)
      rp.fail("particle " + std::to_string(g.init.id) + " has material index " + std::to_string(g.init.material) +
              " of " + std::to_string(nm));
    if (!isfinite(g.init.x) || !isfinite(g.init.v) || !isfinite(g.init.omega) || !isfinite(g.force) ||
        !isfinite(g.torque))
      rp.fail("particle " + std::to_string(g.init.id) + " has a non-finite value");
  }
  finish(rp);
  if (prev >= next_id) rt.fail("next particle id " + std::to_string(next_id) + " is not above the largest id");

  // --- WALL
  Reader rw = section(f, "WALL");
  const std::size_t nw = rw.count(1, "walls");
  if (nw != sim.walls().size())
    mismatch("the checkpoint has " + std::to_string(nw) + " walls, the case " + std::to_string(sim.walls().size()));
  std::vector<walls::Wall> ws(nw);
  for (std::size_t k = 0; k < nw; ++k) {
    walls::Wall& w = ws[k];
    w.name = rw.str();
    const std::uint8_t kind = rw.u8();
    if (kind > static_cast<std::uint8_t>(walls::WallKind::sphere))
      rw.fail("unknown wall kind " + std::to_string(kind));
    w.kind = static_cast<walls::WallKind>(kind);
    w.material = rw.i32();
    w.point = rw.vec();
    w.normal = rw.vec();
    w.radius = rw.f64();
    w.length = rw.f64();
    w.motion = read_motion(rw);
    w.velocity = rw.vec();
    w.displacement = rw.vec();
    w.force = rw.vec();
    w.torque = rw.vec();
    w.contacts = rw.i32();
    const walls::Wall& c = sim.walls()[k];
    if (w.name != c.name)
      mismatch("wall " + std::to_string(k) + " is '" + w.name + "' in the checkpoint, '" + c.name +
               "' in the case (walls must be the same, in the same order)");
    if (w.kind != c.kind || w.material != c.material)
      mismatch("wall '" + w.name + "' has another kind or material in the case");
    if (!isfinite(w.point) || !isfinite(w.velocity) || !isfinite(w.displacement))
      rw.fail("wall '" + w.name + "' has a non-finite value");
  }
  finish(rw);

  // --- PHIS, WHIS
  std::vector<ident_t> ids(np);
  for (std::size_t k = 0; k < np; ++k) ids[k] = grains[k].init.id;
  auto known = [&](ident_t id) { return std::binary_search(ids.begin(), ids.end(), id); };
  Reader rh = section(f, "PHIS");
  const std::size_t nph = rh.count(64, "pair histories");
  std::vector<sim::Simulation::SavedPairHistory> ph(nph);
  for (auto& h : ph) {
    h.a = rh.i64();
    h.b = rh.i64();
    h.h = read_history(rh);
    if (!(h.a < h.b) || !known(h.a) || !known(h.b))
      rh.fail("contact history of unknown pair (" + std::to_string(h.a) + ", " + std::to_string(h.b) + ")");
  }
  finish(rh);
  Reader rwh = section(f, "WHIS");
  const std::size_t nwh = rwh.count(60, "wall histories");
  std::vector<sim::Simulation::SavedWallHistory> wh(nwh);
  for (auto& h : wh) {
    h.a = rwh.i64();
    h.w = rwh.i32();
    h.h = read_history(rwh);
    if (!known(h.a) || h.w < 0 || static_cast<std::size_t>(h.w) >= nw)
      rwh.fail("wall contact history of unknown grain " + std::to_string(h.a) + " or wall " + std::to_string(h.w));
  }
  finish(rwh);
  if (f.sections.count(tag("THIS"))) {
    Reader rt = section(f, "THIS");
    const std::size_t nt = rt.count(40, "tangential histories");
    if (nt != nph + nwh) rt.fail("expected one entry per pair and wall history");
    for (auto& h : ph) h.h.t = read_tangential(rt);
    for (auto& h : wh) h.h.t = read_tangential(rt);
    finish(rt);
  }

  // --- BOND (version 3)
  sim::BondTable bonds;
  if (f.sections.count(tag("BOND"))) {
    Reader rb = section(f, "BOND");
    constexpr std::size_t kBondRec = 16 + 5 * 8 + 3 + 8 + 8 + 24 + 8 + 24 + 24;
    const std::size_t nb = rb.count(kBondRec, "bonds");
    for (std::size_t k = 0; k < nb; ++k) {
      const ident_t a = rb.i64(), b = rb.i64();
      const double kn = rb.f64(), ks = rb.f64(), rad = rb.f64(), sc = rb.f64(), tc = rb.f64();
      const std::uint8_t crit = rb.u8(), intact = rb.u8(), mode = rb.u8();
      const std::int64_t brk = rb.i64();
      contact::bond::BondLoad ld;
      ld.fn = rb.f64();
      ld.fs = rb.vec();
      ld.mn = rb.f64();
      ld.ms = rb.vec();
      ld.n = rb.vec();
      const std::string which = "bond (" + std::to_string(a) + ", " + std::to_string(b) + ")";
      if (!(a < b) || !known(a) || !known(b)) rb.fail(which + " between unknown grains");
      if (!(kn > 0) || !(ks > 0) || !(rad > 0) || !(sc > 0) || !(tc > 0) || !std::isfinite(kn) || !std::isfinite(ks) ||
          !std::isfinite(rad))
        rb.fail(which + " has an invalid stiffness, radius or strength");
      if (crit > 1 || intact > 1 || mode > 3 || (intact == 1) != (mode == 0))
        rb.fail(which + " has an invalid criterion, state or break mode");
      if (!std::isfinite(ld.fn) || !std::isfinite(ld.mn) || !isfinite(ld.fs) || !isfinite(ld.ms) || !isfinite(ld.n))
        rb.fail(which + " has a non-finite force or moment");
      bonds.push_back(a, b, kn, ks, rad, sc, tc, static_cast<contact::bond::Criterion>(crit));
      bonds.intact.back() = intact;
      bonds.mode.back() = mode;
      bonds.break_step.back() = brk;
      bonds.load.back() = ld;
    }
    finish(rb);
  }

  // --- everything checked: apply
  std::vector<ident_t> old;
  old.reserve(sim.particles().n_owned());
  for (std::size_t k = 0; k < sim.particles().n_owned(); ++k) old.push_back(sim.particles().id[k]);
  if (!old.empty()) sim.remove_particles(old);
  // Contact rows from before refer to grains that are gone; the restored history replaces them.
  sim.pair_contacts().resize(0);
  sim.wall_contacts().resize(0);
  for (const Grain& g : grains) sim.add_particle(g.init);
  auto& p = sim.particles();
  for (const Grain& g : grains) {
    const auto s = static_cast<std::size_t>(p.slot_of(g.init.id));
    p.q[s] = g.q;
    p.force[s] = g.force;
    p.torque[s] = g.torque;
    p.contacts[s] = g.contacts;
  }
  p.set_next_id(next_id);
  for (std::size_t k = 0; k < nw; ++k) {
    walls::Wall& w = sim.walls()[k];
    w.point = ws[k].point;
    w.normal = ws[k].normal;
    w.radius = ws[k].radius;
    w.length = ws[k].length;
    w.motion = ws[k].motion;
    w.velocity = ws[k].velocity;
    w.displacement = ws[k].displacement;
    w.force = ws[k].force;
    w.torque = ws[k].torque;
    w.contacts = ws[k].contacts;
  }
  sim.set_dt(dt);
  sim.set_gravity(gravity);
  sim.restore_history(std::move(ph), std::move(wh));
  sim.restore_bonds(std::move(bonds));
  sim.set_time(time, step);
}

}  // namespace

}  // namespace granum::io
