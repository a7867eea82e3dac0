#include "granum/calibrate/measured_curve.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include <fmt/format.h>

#include "granum/core/error.hpp"

namespace granum::calibrate {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  for (char ch : line) {
    if (ch == ',') {
      out.push_back(cell);
      cell.clear();
    } else if (ch != '\r') {
      cell += ch;
    }
  }
  out.push_back(cell);
  for (auto& s : out) {  // trim
    const auto a = s.find_first_not_of(" \t");
    const auto b = s.find_last_not_of(" \t");
    s = a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
  }
  return out;
}

std::string names(const std::vector<std::string>& h) {
  std::string s;
  for (const auto& n : h) s += (s.empty() ? "\"" : ", \"") + n + "\"";
  return s;
}

}  // namespace

Curve read_curve(const std::string& file, const std::string& xcol, const std::string& ycol, bool strict,
                 double x_factor, double y_factor) {
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("{}: cannot open the curve file (does it exist?)", file));
  std::string line;
  int lineno = 0;
  std::vector<std::string> header;
  int ix = -1, iy = -1;
  Curve c;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    const auto cells = split(line);
    if (header.empty()) {
      header = cells;
      for (int k = 0; k < static_cast<int>(header.size()); ++k) {
        if (header[k] == xcol && ix < 0) ix = k;
        if (header[k] == ycol && iy < 0) iy = k;
      }
      for (const auto& [col, i] : {std::pair{xcol, ix}, std::pair{ycol, iy}})
        if (i < 0)
          throw InputError(fmt::format("{}:{}: no column \"{}\" in the header; expected one of {}", file, lineno, col,
                                       names(header)));
      continue;
    }
    double v[2];
    const int cols[2] = {ix, iy};
    for (int j = 0; j < 2; ++j) {
      const std::string& name = header[cols[j]];
      if (cols[j] >= static_cast<int>(cells.size()))
        throw InputError(fmt::format("{}:{}: {} = (missing): the row has {} cells; expected {} as in the header", file,
                                     lineno, name, cells.size(), header.size()));
      const std::string& s = cells[cols[j]];
      char* end = nullptr;
      errno = 0;
      v[j] = std::strtod(s.c_str(), &end);
      if (s.empty() || end != s.c_str() + s.size())
        throw InputError(
            fmt::format("{}:{}: {} = \"{}\" is not a number; expected a finite number", file, lineno, name, s));
      if (!std::isfinite(v[j]))
        throw InputError(
            fmt::format("{}:{}: {} = {} is not finite; expected a finite number (remove the row or fill "
                        "the value)",
                        file, lineno, name, s));
    }
    const double x = v[0] * x_factor, y = v[1] * y_factor;
    if (!c.x.empty() && (strict ? !(x > c.x.back()) : x < c.x.back()))
      throw InputError(
          fmt::format("{}:{}: {} = {} is {} the previous row's {}; expected an abscissa that {} "
                      "(sort the rows, or keep one branch: loading only)",
                      file, lineno, xcol, cells[ix], x < c.x.back() ? "below" : "equal to", c.x.back() / x_factor,
                      strict ? "increases row by row" : "never decreases"));
    c.x.push_back(x);
    c.y.push_back(y);
  }
  if (header.empty()) throw InputError(fmt::format("{}: empty; expected a header row and data rows", file));
  if (c.x.size() < 2) throw InputError(fmt::format("{}: {} data rows; expected at least 2", file, c.x.size()));
  return c;
}

std::optional<double> interpolate(const Curve& c, double x) {
  if (c.x.empty() || x < c.x.front() || x > c.x.back()) return std::nullopt;
  // the first row at or past x (a non-decreasing abscissa: its first row of a repeated x)
  const auto it = std::lower_bound(c.x.begin(), c.x.end(), x);
  const std::size_t k = static_cast<std::size_t>(it - c.x.begin());
  if (c.x[k] == x || k == 0) return c.y[k];
  const double t = (x - c.x[k - 1]) / (c.x[k] - c.x[k - 1]);
  return c.y[k - 1] + t * (c.y[k] - c.y[k - 1]);
}

Curve mean_and_band(const std::vector<Curve>& repeats, const std::vector<std::string>& files) {
  if (repeats.size() == 1) return repeats[0];
  double a = repeats[0].x.front(), b = repeats[0].x.back();
  for (const auto& r : repeats) {
    a = std::max(a, r.x.front());
    b = std::min(b, r.x.back());
  }
  if (!(a < b))
    throw InputError(
        fmt::format("{} and the other repeats: no common abscissa range; expected repeats of the same "
                    "test over overlapping ranges",
                    files[0]));
  Curve m;
  m.repeats = static_cast<int>(repeats.size());
  for (double x : repeats[0].x) {
    if (x < a || x > b) continue;
    double sum = 0, lo = INFINITY, hi = -INFINITY;
    for (const auto& r : repeats) {
      const double y = *interpolate(r, x);
      sum += y;
      lo = std::min(lo, y);
      hi = std::max(hi, y);
    }
    m.x.push_back(x);
    m.y.push_back(sum / static_cast<double>(repeats.size()));
    m.lo.push_back(lo);
    m.hi.push_back(hi);
  }
  if (m.x.size() < 2)
    throw InputError(
        fmt::format("{}: fewer than 2 of its rows lie in the range all repeats cover; expected repeats "
                    "over overlapping ranges",
                    files[0]));
  return m;
}

std::optional<double> curve_feature(const Curve& c, const Feature& f) {
  if (c.x.empty()) return std::nullopt;
  switch (f.kind) {
    case FeatureKind::peak:
      return *std::max_element(c.y.begin(), c.y.end());
    case FeatureKind::x_at_peak:
      return c.x[static_cast<std::size_t>(std::max_element(c.y.begin(), c.y.end()) - c.y.begin())];
    case FeatureKind::slope: {
      // least-squares line through the rows with x in [lo, hi]
      double n = 0, sx = 0, sy = 0;
      for (std::size_t k = 0; k < c.x.size(); ++k)
        if (c.x[k] >= f.range_lo && c.x[k] <= f.range_hi) {
          n += 1;
          sx += c.x[k];
          sy += c.y[k];
        }
      if (n < 2) return std::nullopt;
      const double mx = sx / n, my = sy / n;
      double sxx = 0, sxy = 0;
      for (std::size_t k = 0; k < c.x.size(); ++k)
        if (c.x[k] >= f.range_lo && c.x[k] <= f.range_hi) {
          sxx += (c.x[k] - mx) * (c.x[k] - mx);
          sxy += (c.x[k] - mx) * (c.y[k] - my);
        }
      if (!(sxx > 0)) return std::nullopt;
      return sxy / sxx;
    }
    case FeatureKind::y_at_x:
      return interpolate(c, f.at);
    case FeatureKind::x_at_y:
      // the first crossing of y = at, interpolated between the two rows around it
      for (std::size_t k = 0; k < c.x.size(); ++k) {
        if (c.y[k] == f.at) return c.x[k];
        if (k > 0 && (c.y[k - 1] - f.at) * (c.y[k] - f.at) < 0) {
          const double t = (f.at - c.y[k - 1]) / (c.y[k] - c.y[k - 1]);
          return c.x[k - 1] + t * (c.x[k] - c.x[k - 1]);
        }
      }
      return std::nullopt;
    case FeatureKind::json:
      return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace granum::calibrate
