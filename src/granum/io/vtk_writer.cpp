// XML VTK output (UnstructuredGrid .vtu, PolyData .vtp, Collection .pvd), ASCII or appended raw
// binary with UInt64 block headers. Grains are written in id order, so two runs that agree give
// identical files whatever the store order.
#include "granum/io/vtk_writer.hpp"

#include "granum/contact/bond/parallel_bond.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "granum/contact/bond/parallel_bond.hpp"
#include "granum/io/atomic_file.hpp"

namespace granum::io {

namespace {

constexpr int kSegments = 48;

template <class T>
constexpr const char* vtk_type();
template <>
constexpr const char* vtk_type<double>() {
  return "Float64";
}
template <>
constexpr const char* vtk_type<std::int64_t>() {
  return "Int64";
}
template <>
constexpr const char* vtk_type<std::int32_t>() {
  return "Int32";
}
template <>
constexpr const char* vtk_type<std::uint8_t>() {
  return "UInt8";
}

const char* byte_order() { return std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian"; }

// One XML VTK document: DataArrays go inline (ASCII) or into the appended block (binary).
class Doc {
 public:
  explicit Doc(bool binary) : binary_(binary) {}
  std::string xml;

  void line(int indent, std::string_view s) {
    xml.append(static_cast<std::size_t>(2 * indent), ' ');
    xml.append(s);
    xml.push_back('\n');
  }

  template <class T>
  void array(int indent, std::string_view name, int ncomp, const std::vector<T>& v, std::string_view extra = {}) {
    std::string head = fmt::format("<DataArray type=\"{}\"", vtk_type<T>());
    if (!name.empty()) head += fmt::format(" Name=\"{}\"", name);
    if (ncomp > 1) head += fmt::format(" NumberOfComponents=\"{}\"", ncomp);
    if (!extra.empty()) head += fmt::format(" {}", extra);
    if (binary_) {
      head += fmt::format(" format=\"appended\" offset=\"{}\"/>", blob_.size());
      line(indent, head);
      const std::uint64_t nbytes = v.size() * sizeof(T);
      blob_.append(reinterpret_cast<const char*>(&nbytes), sizeof nbytes);
      if (!v.empty()) blob_.append(reinterpret_cast<const char*>(v.data()), nbytes);
      return;
    }
    head += " format=\"ascii\">";
    line(indent, head);
    const std::size_t per_line = ncomp > 1 ? static_cast<std::size_t>(ncomp) : 8;
    std::string body;
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (k % per_line == 0) body.append(static_cast<std::size_t>(2 * indent + 2), ' ');
      if constexpr (std::is_same_v<T, std::uint8_t>)
        body += fmt::format("{}", static_cast<int>(v[k]));
      else
        body += fmt::format("{}", v[k]);
      body.push_back((k + 1) % per_line == 0 || k + 1 == v.size() ? '\n' : ' ');
    }
    xml += body;
    line(indent, "</DataArray>");
  }

  std::string finish() {
    if (binary_) {
      xml += "  <AppendedData encoding=\"raw\">\n   _";
      xml += blob_;
      xml += "\n  </AppendedData>\n";
    }
    xml += "</VTKFile>\n";
    return std::move(xml);
  }

 private:
  bool binary_;
  std::string blob_;
};

std::vector<double> flat(const std::vector<Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const Vec3& a : v) {
    out.push_back(a.x);
    out.push_back(a.y);
    out.push_back(a.z);
  }
  return out;
}

void header(Doc& d, const char* type) {
  d.line(0, "<?xml version=\"1.0\"?>");
  d.line(0, fmt::format("<VTKFile type=\"{}\" version=\"1.0\" byte_order=\"{}\" header_type=\"UInt64\">", type,
                        byte_order()));
}

void field_data(Doc& d, const sim::Simulation& sim) {
  d.line(2, "<FieldData>");
  d.array(3, "TimeValue", 1, std::vector<double>{sim.time()}, "NumberOfTuples=\"1\"");
  d.array(3, "step", 1, std::vector<std::int64_t>{sim.step_count()}, "NumberOfTuples=\"1\"");
  d.line(2, "</FieldData>");
}

// Two unit vectors orthogonal to m and to each other.
void basis(const Vec3& m, Vec3& t1, Vec3& t2) {
  const Vec3 a = std::fabs(m.x) <= std::fabs(m.y) && std::fabs(m.x) <= std::fabs(m.z) ? Vec3{1, 0, 0}
                 : std::fabs(m.y) <= std::fabs(m.z)                                   ? Vec3{0, 1, 0}
                                                                                      : Vec3{0, 0, 1};
  t1 = cross(m, a);
  t1 = t1 / norm(t1);
  t2 = cross(m, t1);
}

// Bounding box of the grains (spheres included), or the domain when there are none.
void bounds(const sim::Simulation& sim, Vec3& lo, Vec3& hi) {
  const auto& p = sim.particles();
  if (p.n_owned() == 0) {
    lo = sim.config().domain.lo;
    hi = sim.config().domain.hi;
    return;
  }
  lo = {1e300, 1e300, 1e300};
  hi = {-1e300, -1e300, -1e300};
  for (std::size_t k = 0; k < p.n_owned(); ++k)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p.x[k][a] - p.radius[k]);
      hi[a] = std::max(hi[a], p.x[k][a] + p.radius[k]);
    }
}

std::string particles_vtu(const sim::Simulation& sim, bool binary) {
  const auto& p = sim.particles();
  const auto& order = p.by_id();
  const std::size_t n = order.size();
  std::vector<double> x, v, w, f, t, q, r;
  std::vector<std::int64_t> id, conn, offs;
  std::vector<std::int32_t> mat, cnt;
  x.reserve(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto s = static_cast<std::size_t>(order[k]);
    for (int a = 0; a < 3; ++a) {
      x.push_back(p.x[s][a]);
      v.push_back(p.v[s][a]);
      w.push_back(p.omega[s][a]);
      f.push_back(p.force[s][a]);
      t.push_back(p.torque[s][a]);
    }
    q.insert(q.end(), {p.q[s].w, p.q[s].x, p.q[s].y, p.q[s].z});
    r.push_back(p.radius[s]);
    id.push_back(p.id[s]);
    mat.push_back(p.material[s]);
    cnt.push_back(p.contacts[s]);
    conn.push_back(static_cast<std::int64_t>(k));
    offs.push_back(static_cast<std::int64_t>(k + 1));
  }
  Doc d(binary);
  header(d, "UnstructuredGrid");
  d.line(1, "<UnstructuredGrid>");
  field_data(d, sim);
  d.line(2, fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">", n, n));
  d.line(3, "<PointData Scalars=\"radius\" Vectors=\"velocity\">");
  d.array(4, "id", 1, id);
  d.array(4, "radius", 1, r);
  d.array(4, "material", 1, mat);
  d.array(4, "velocity", 3, v);
  d.array(4, "angular_velocity", 3, w);
  d.array(4, "force", 3, f);
  d.array(4, "torque", 3, t);
  d.array(4, "contacts", 1, cnt);
  d.array(4, "orientation", 4, q);
  d.line(3, "</PointData>");
  d.line(3, "<Points>");
  d.array(4, "position", 3, x);
  d.line(3, "</Points>");
  d.line(3, "<Cells>");
  d.array(4, "connectivity", 1, conn);
  d.array(4, "offsets", 1, offs);
  d.array(4, "types", 1, std::vector<std::uint8_t>(n, 1));  // VTK_VERTEX
  d.line(3, "</Cells>");
  d.line(2, "</Piece>");
  d.line(1, "</UnstructuredGrid>");
  return d.finish();
}

struct Mesh {
  std::vector<Vec3> pts;
  std::vector<std::int64_t> conn, offs;
  std::vector<std::int32_t> wall;  // per cell
  void poly(std::initializer_list<std::int64_t> ids, int w) {
    conn.insert(conn.end(), ids);
    offs.push_back(static_cast<std::int64_t>(conn.size()));
    wall.push_back(w);
  }
};

void wall_mesh(const walls::Wall& wl, int index, const Vec3& lo, const Vec3& hi, Mesh& m) {
  const auto base = static_cast<std::int64_t>(m.pts.size());
  const Vec3 nrm = norm(wl.normal) > 0 ? wl.normal / norm(wl.normal) : Vec3{0, 0, 1};
  Vec3 t1, t2;
  basis(nrm, t1, t2);
  switch (wl.kind) {
    case walls::WallKind::plane: {
      // Square patch centred on the projection of the grains' box centre, as wide as its diagonal.
      const Vec3 b = 0.5 * (lo + hi);
      const Vec3 c = b - dot(b - wl.point, nrm) * nrm;
      real_t h = 0.5 * norm(hi - lo);
      if (!(h > 0) || !std::isfinite(h)) h = 1;
      m.pts.push_back(c - h * t1 - h * t2);
      m.pts.push_back(c + h * t1 - h * t2);
      m.pts.push_back(c + h * t1 + h * t2);
      m.pts.push_back(c - h * t1 + h * t2);
      m.poly({base, base + 1, base + 2, base + 3}, index);
      break;
    }
    case walls::WallKind::disk: {
      m.pts.push_back(wl.point);
      for (int k = 0; k < kSegments; ++k) {
        const real_t a = 2 * pi * k / kSegments;
        m.pts.push_back(wl.point + wl.radius * (std::cos(a) * t1 + std::sin(a) * t2));
      }
      for (int k = 0; k < kSegments; ++k) m.poly({base, base + 1 + k, base + 1 + (k + 1) % kSegments}, index);
      break;
    }
    case walls::WallKind::cylinder: {
      for (int end = 0; end < 2; ++end)
        for (int k = 0; k < kSegments; ++k) {
          const real_t a = 2 * pi * k / kSegments;
          m.pts.push_back(wl.point + (end ? wl.length : 0.0) * nrm + wl.radius * (std::cos(a) * t1 + std::sin(a) * t2));
        }
      for (int k = 0; k < kSegments; ++k) {
        const int k1 = (k + 1) % kSegments;
        m.poly({base + k, base + k1, base + kSegments + k1, base + kSegments + k}, index);
      }
      break;
    }
    case walls::WallKind::sphere: {
      // Latitude rings between the two poles (points base and base + 1); triangles at the poles,
      // quads between rings.
      constexpr int rings = kSegments / 2 - 1;
      m.pts.push_back(wl.point - wl.radius * nrm);
      m.pts.push_back(wl.point + wl.radius * nrm);
      for (int i = 1; i <= rings; ++i) {
        const real_t th = pi * i / (rings + 1);  // polar angle from the lower pole
        for (int k = 0; k < kSegments; ++k) {
          const real_t a = 2 * pi * k / kSegments;
          m.pts.push_back(wl.point +
                          wl.radius * (-std::cos(th) * nrm + std::sin(th) * (std::cos(a) * t1 + std::sin(a) * t2)));
        }
      }
      auto ring = [&](int i, int k) { return base + 2 + static_cast<std::int64_t>(i) * kSegments + k % kSegments; };
      for (int k = 0; k < kSegments; ++k) {
        m.poly({base, ring(0, k + 1), ring(0, k)}, index);
        for (int i = 0; i + 1 < rings; ++i)
          m.poly({ring(i, k), ring(i, k + 1), ring(i + 1, k + 1), ring(i + 1, k)}, index);
        m.poly({base + 1, ring(rings - 1, k), ring(rings - 1, k + 1)}, index);
      }
      break;
    }
  }
}

std::string walls_vtp(const sim::Simulation& sim, bool binary) {
  Vec3 lo, hi;
  bounds(sim, lo, hi);
  Mesh m;
  for (std::size_t k = 0; k < sim.walls().size(); ++k) wall_mesh(sim.walls()[k], static_cast<int>(k), lo, hi, m);
  std::vector<Vec3> force, vel, disp;
  for (int w : m.wall) {
    const auto& wl = sim.walls()[static_cast<std::size_t>(w)];
    force.push_back(wl.force);
    vel.push_back(wl.velocity);
    disp.push_back(wl.displacement);
  }
  Doc d(binary);
  header(d, "PolyData");
  for (std::size_t k = 0; k < sim.walls().size(); ++k)
    d.line(0, fmt::format("<!-- wall {}: {} -->", k, sim.walls()[k].name));
  d.line(1, "<PolyData>");
  field_data(d, sim);
  d.line(2, fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
                        "NumberOfPolys=\"{}\">",
                        m.pts.size(), m.offs.size()));
  d.line(3, "<CellData Scalars=\"wall\">");
  d.array(4, "wall", 1, m.wall);
  d.array(4, "force", 3, flat(force));
  d.array(4, "velocity", 3, flat(vel));
  d.array(4, "displacement", 3, flat(disp));
  d.line(3, "</CellData>");
  d.line(3, "<Points>");
  d.array(4, "position", 3, flat(m.pts));
  d.line(3, "</Points>");
  d.line(3, "<Polys>");
  d.array(4, "connectivity", 1, m.conn);
  d.array(4, "offsets", 1, m.offs);
  d.line(3, "</Polys>");
  d.line(2, "</Piece>");
  d.line(1, "</PolyData>");
  return d.finish();
}

std::string contacts_vtp(const sim::Simulation& sim, bool binary) {
  const auto& pc = sim.pair_contacts();
  const auto& p = sim.particles();
  const Domain& dom = sim.config().domain;
  // Touching rows in (id_i, id_j) order.
  std::vector<std::size_t> rows;
  const std::vector<index_t> row_i = pc.first_grains();
  for (std::size_t r = 0; r < pc.size(); ++r)
    if (pc.touching[r]) rows.push_back(r);
  std::sort(rows.begin(), rows.end(), [&](std::size_t a, std::size_t b) {
    const ident_t ia = p.id[static_cast<std::size_t>(row_i[a])], ib = p.id[static_cast<std::size_t>(row_i[b])];
    return ia != ib ? ia < ib : p.id[static_cast<std::size_t>(pc.j[a])] < p.id[static_cast<std::size_t>(pc.j[b])];
  });
  std::vector<Vec3> pts;
  std::vector<std::int64_t> conn, offs, ida, idb;
  std::vector<double> fn, ft, ov;
  for (std::size_t r : rows) {
    const auto i = static_cast<std::size_t>(row_i[r]), j = static_cast<std::size_t>(pc.j[r]);
    const Vec3 d = dom.separation(p.x[j], p.x[i]);  // x_i - x_j, minimum image
    const real_t len = norm(d);
    const Vec3 n = len > 0 ? d / len : Vec3{};
    const real_t f_n = dot(pc.f[r], n);
    // Both ends of the line belong to the contact: across a periodic boundary j is drawn at its
    // image next to i.
    conn.push_back(static_cast<std::int64_t>(pts.size()));
    pts.push_back(p.x[i]);
    conn.push_back(static_cast<std::int64_t>(pts.size()));
    pts.push_back(p.x[i] - d);
    offs.push_back(static_cast<std::int64_t>(conn.size()));
    ida.push_back(p.id[i]);
    idb.push_back(p.id[j]);
    fn.push_back(std::fabs(f_n));
    ft.push_back(norm(pc.f[r] - f_n * n));
    ov.push_back(sim.pair_overlap(r));
  }
  Doc d(binary);
  header(d, "PolyData");
  d.line(1, "<PolyData>");
  field_data(d, sim);
  d.line(2, fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" "
                        "NumberOfPolys=\"0\">",
                        pts.size(), offs.size()));
  d.line(3, "<CellData Scalars=\"normal_force\">");
  d.array(4, "normal_force", 1, fn);
  d.array(4, "tangential_force", 1, ft);
  d.array(4, "overlap", 1, ov);
  d.array(4, "id_i", 1, ida);
  d.array(4, "id_j", 1, idb);
  d.line(3, "</CellData>");
  d.line(3, "<Points>");
  d.array(4, "position", 3, flat(pts));
  d.line(3, "</Points>");
  d.line(3, "<Lines>");
  d.array(4, "connectivity", 1, conn);
  d.array(4, "offsets", 1, offs);
  d.line(3, "</Lines>");
  d.line(2, "</Piece>");
  d.line(1, "</PolyData>");
  return d.finish();
}

// Parallel bonds: the intact ones as lines between the grain centres, with their peak stresses
// (contact/bond/parallel_bond.hpp, P&C Eq. 11) and the fraction of strength used; the broken
// ones as points midway between their grains, with the mode and step of their breakage. Rows in
// table (id) order.
std::string bonds_vtp(const sim::Simulation& sim, bool binary, bool intact) {
  namespace cb = contact::bond;
  const auto& b = sim.bonds();
  const auto& p = sim.particles();
  const Domain& dom = sim.config().domain;
  std::vector<Vec3> pts;
  std::vector<std::int64_t> conn, offs, ida, idb, step, mode;
  std::vector<double> sigma, tau, used, fn;
  for (std::size_t r = 0; r < b.size(); ++r) {
    if ((b.intact[r] != 0) != intact || b.i[r] < 0 || b.j[r] < 0) continue;
    const auto i = static_cast<std::size_t>(b.i[r]), j = static_cast<std::size_t>(b.j[r]);
    const Vec3 d = dom.separation(p.x[j], p.x[i]);  // x_i - x_j, minimum image
    if (intact) {
      conn.push_back(static_cast<std::int64_t>(pts.size()));
      pts.push_back(p.x[i]);
      conn.push_back(static_cast<std::int64_t>(pts.size()));
      pts.push_back(p.x[i] - d);
      const cb::BondStress st = cb::stress(b.load[r], cb::section_of(b.rb[r]));
      sigma.push_back(st.sigma);
      tau.push_back(st.tau);
      used.push_back(std::max(std::max(st.sigma, real_t{0}) / b.sigma_c[r], st.tau / b.tau_c[r]));
      fn.push_back(b.load[r].fn);
    } else {
      conn.push_back(static_cast<std::int64_t>(pts.size()));
      pts.push_back(p.x[i] - 0.5 * d);
      step.push_back(b.break_step[r]);
      mode.push_back(b.mode[r]);
    }
    offs.push_back(static_cast<std::int64_t>(conn.size()));
    ida.push_back(b.id_i[r]);
    idb.push_back(b.id_j[r]);
  }
  Doc doc(binary);
  header(doc, "PolyData");
  doc.line(1, "<PolyData>");
  field_data(doc, sim);
  doc.line(2, fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"{}\" "
                          "NumberOfStrips=\"0\" NumberOfPolys=\"0\">",
                          pts.size(), intact ? 0 : offs.size(), intact ? offs.size() : 0));
  if (intact) {
    doc.line(3, "<CellData Scalars=\"sigma\">");
    doc.array(4, "sigma", 1, sigma);
    doc.array(4, "tau", 1, tau);
    doc.array(4, "strength_used", 1, used);
    doc.array(4, "normal_force", 1, fn);
  } else {
    doc.line(3, "<CellData Scalars=\"mode\">");
    doc.array(4, "mode", 1, mode);
    doc.array(4, "break_step", 1, step);
  }
  doc.array(4, "id_i", 1, ida);
  doc.array(4, "id_j", 1, idb);
  doc.line(3, "</CellData>");
  doc.line(3, "<Points>");
  doc.array(4, "position", 3, flat(pts));
  doc.line(3, "</Points>");
  const char* cells = intact ? "Lines" : "Verts";
  doc.line(3, fmt::format("<{}>", cells));
  doc.array(4, "connectivity", 1, conn);
  doc.array(4, "offsets", 1, offs);
  doc.line(3, fmt::format("</{}>", cells));
  doc.line(2, "</Piece>");
  doc.line(1, "</PolyData>");
  return doc.finish();
}

std::string frame_name(const char* stem, int k, const char* ext) { return fmt::format("{}_{:06d}.{}", stem, k, ext); }

std::string pvd(const std::vector<double>& times, const char* stem, const char* ext, std::size_t first = 0) {
  std::string s = "<?xml version=\"1.0\"?>\n";
  s += fmt::format("<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"{}\">\n  <Collection>\n", byte_order());
  for (std::size_t k = first; k < times.size(); ++k)
    s += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n", times[k],
                     frame_name(stem, static_cast<int>(k), ext));
  s += "  </Collection>\n</VTKFile>\n";
  return s;
}

}  // namespace

VtkSeries::VtkSeries(std::filesystem::path dir, VtkOptions opt) : dir_(std::move(dir)), opt_(opt) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("cannot create the output folder '" + dir_.string() + "': " + ec.message());
}

void VtkSeries::write_frame(const sim::Simulation& sim) {
  const int k = frames();
  write_atomically(dir_ / frame_name("particles", k, "vtu"), particles_vtu(sim, opt_.binary));
  write_atomically(dir_ / frame_name("walls", k, "vtp"), walls_vtp(sim, opt_.binary));
  if (opt_.contacts) write_atomically(dir_ / frame_name("contacts", k, "vtp"), contacts_vtp(sim, opt_.binary));
  // bond frames from the first frame with bonds on (after a restart: the first such file there is)
  const bool bonds = sim.bonds().size() > 0;
  if (bonds && bond_first_ < 0) {
    bond_first_ = k;
    for (int j = 0; j < k; ++j)
      if (std::filesystem::exists(dir_ / frame_name("bonds", j, "vtp"))) {
        bond_first_ = j;
        break;
      }
  }
  if (bonds) {
    write_atomically(dir_ / frame_name("bonds", k, "vtp"), bonds_vtp(sim, opt_.binary, true));
    write_atomically(dir_ / frame_name("broken_bonds", k, "vtp"), bonds_vtp(sim, opt_.binary, false));
  }
  times_.push_back(sim.time());
  write_atomically(dir_ / "particles.pvd", pvd(times_, "particles", "vtu"));
  write_atomically(dir_ / "walls.pvd", pvd(times_, "walls", "vtp"));
  if (opt_.contacts) write_atomically(dir_ / "contacts.pvd", pvd(times_, "contacts", "vtp"));
  if (bonds) {
    const auto first = static_cast<std::size_t>(bond_first_);
    write_atomically(dir_ / "bonds.pvd", pvd(times_, "bonds", "vtp", first));
    write_atomically(dir_ / "broken_bonds.pvd", pvd(times_, "broken_bonds", "vtp", first));
  }
}

}  // namespace granum::io
