// Granule files (granule_file.hpp): a commented header, then granum's particle CSV.
#include "granum/io/granule_file.hpp"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
#include <map>
#include <sstream>

#include "granum/core/error.hpp"
#include "granum/io/atomic_file.hpp"

namespace granum::io {

namespace {
constexpr const char* kMagic = "# granum granule 1";

std::string g(double v) { return fmt::format("{}", v); }  // shortest text that reads back exactly
}  // namespace

void write_granule(const std::filesystem::path& path, const generate::Granule& gr, const std::string& material) {
  std::string s = fmt::format("{}\n", kMagic);
  s += fmt::format("# diameter_m = {}\n# porosity = {}\n# porosity_target = {}\n# seed = {}\n# count = {}\n",
                   g(gr.spec.diameter), g(gr.porosity), g(gr.spec.porosity), gr.spec.seed, gr.x.size());
  s += fmt::format("# coordination = {}\n# gap_tolerance = {}\n# bond_pairs = {}\n# max_overlap = {}\n",
                   g(gr.coordination), g(gr.spec.gap_tolerance), gr.bond_pairs, g(gr.max_overlap));
  s += "id,radius,material,x,y,z\n";
  for (std::size_t k = 0; k < gr.x.size(); ++k)
    s += fmt::format("{},{},{},{},{},{}\n", gr.id[k], g(gr.radius[k]), material, g(gr.x[k].x), g(gr.x[k].y),
                     g(gr.x[k].z));
  write_atomically(path, s);
}

GranuleFile read_granule(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open the granule file");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  auto fail = [&](int line, const std::string& what) -> void {
    throw InputError(fmt::format("{}:{}: {}", path.string(), line, what));
  };
  if (text.empty())
    fail(1, "the file is empty; expected a granum granule file, first line '" + std::string(kMagic) + "'");
  std::istringstream lines(text);
  std::string line;
  int ln = 0;
  std::map<std::string, std::pair<std::string, int>> head;  // key -> (value, line)
  while (std::getline(lines, line)) {
    ++ln;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (ln == 1) {
      if (line != kMagic)
        fail(1, fmt::format("not a granum granule file: expected the first line '{}', found '{}'", kMagic,
                            line.substr(0, 60)));
      continue;
    }
    if (line.empty() || line[0] != '#') break;
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    auto trim = [](std::string t) {
      const auto b = t.find_first_not_of(" \t#");
      const auto e = t.find_last_not_of(" \t");
      return b == std::string::npos ? std::string() : t.substr(b, e - b + 1);
    };
    head[trim(line.substr(0, eq))] = {trim(line.substr(eq + 1)), ln};
  }
  GranuleFile f;
  auto num = [&](const char* key, auto& out) {
    auto it = head.find(key);
    if (it == head.end()) fail(ln, fmt::format("the header has no '{}' line", key));
    const std::string& v = it->second.first;
    auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
    if (v.empty() || ec != std::errc() || p != v.data() + v.size())
      fail(it->second.second, fmt::format("{} = '{}' is not a number", key, v));
  };
  num("diameter_m", f.diameter);
  num("porosity", f.porosity);
  num("porosity_target", f.porosity_target);
  num("seed", f.seed);
  num("count", f.count);
  num("coordination", f.coordination);
  num("gap_tolerance", f.gap_tolerance);
  num("bond_pairs", f.bond_pairs);
  if (head.count("max_overlap")) {  // optional: older files lack it
    num("max_overlap", f.max_overlap);
    if (!(f.max_overlap >= 0)) fail(head["max_overlap"].second, "max_overlap must be >= 0 [-]");
  }
  if (!(f.diameter > 0)) fail(head["diameter_m"].second, "diameter_m must be > 0 [m]");
  if (f.count < 1) fail(head["count"].second, "count must be >= 1");
  // A file cut short while written elsewhere: the last row without its newline, or fewer rows.
  int total = 0;
  for (char c : text) total += c == '\n';
  if (text.back() != '\n') fail(total + 1, "the last line has no end of line: the file is truncated");
  std::istringstream rows(text);
  f.primaries = read_particles_csv(rows, path);
  if (static_cast<std::int64_t>(f.primaries.size()) != f.count)
    fail(total, fmt::format("{} primaries, the header's count is {}: the file is truncated or was edited",
                            f.primaries.size(), f.count));
  return f;
}

}  // namespace granum::io
