// Chung & Ooi (2011), "Benchmark tests for verifying discrete element modelling codes at particle
// impact level", Granular Matter 13:643-656, Tests 4 to 8, run through the program's case files
// (examples/chung-ooi/*.toml, loaded and built as `granum run` does; only the initial velocities,
// the material and the tangential model change per point), each swept over the paper's
// normalised input and compared with the paper's published curve (tests/verify/data/, digitised
// values with their source in the file header):
//   Test 4  alumina and Al alloy on a plane, |v| = 3.9 m/s: e_t = v_t'/v_t and omega' against theta
//   Test 5  steel and polyethylene on a plane, v_n = 5 m/s: R omega'/(mu v_n) against v_t/(mu v_n)
//   Test 6  spinning Al alloy and nylon on a plane: beta = -v_ct'/v_ct against x = 3.5 mu (1+e) v_n/|v_ct|
//   Test 7  two identical Al alloy spheres: opposite spins (no slip: exact, nothing changes) and
//           equal spins (the sphere-on-plane curve of Test 6: m_t*/m_n* = 2/7 and G*/E* are the
//           same for any two spheres of one material, see al-al-spin.toml)
//   Test 8  a small spinning Al alloy sphere on a larger one: tan(recoil) against tan(incidence)
// Error of a sweep against a curve (y_i simulated, r_i published, at the published abscissae):
//   mean error = sum |y_i - r_i| / sum |r_i|,  largest error = max |y_i - r_i| / (sum |r_i| / n)
// (relative to the curve's mean magnitude: beta crosses zero, a pointwise ratio would not exist).
// Asserted: for the recommended model (mindlin_rescale) mean error <= 5 % on Tests 4 and 8, the
// rigid-body limits within 0.5 % (gross sliding: Test 4 e_t = 1 - mu (1+e)/tan theta and
// omega' = 2.5 mu (1+e) v_n / R, Tests 6-8 beta = -1 + x) and e itself; Test 7 with opposite spins
// exact for every model; the stick branch of Tests 6 and 8 (x >= 4.5) negative for `mindlin`;
// Tests 6 and 7 within 5 % up to the end of the microslip peak (x <= 2.1).
// NOT met (printed, examples/chung-ooi/README.md): 5 % on the whole of Tests 6 and 7, for any model. Their
// published stick branch (-0.14 .. -0.34 for Al alloy, -0.12 for nylon) is far more negative than
// any Hertz-Mindlin law with the dashpot c_t = gamma sqrt(m* k_t) gives (about -0.01 .. -0.05); it
// lies between that dashpot on the tangential effective mass 2/7 m* and no tangential dashpot.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "granum/app/case_builder.hpp"
#include "granum/app/case_parser.hpp"
#include "impact_harness.hpp"

using namespace granum;
using contact::TangentialKind;

namespace {

const TangentialKind kModels[] = {TangentialKind::linear, TangentialKind::mindlin, TangentialKind::mindlin_rescale,
                                  TangentialKind::thornton_yin};
// The recommended model (examples/chung-ooi/README.md): energy-conserving, continuous at the slip
// onset, Tests 4 and 8 within 5 %. `mindlin` (the hertz_mindlin preset) is the one whose stick
// branch has the published sign on Tests 6 and 8 (the issue's +0.04 .. +0.21 is gone).
constexpr TangentialKind kRecommended = TangentialKind::mindlin_rescale;
constexpr TangentialKind kDefault = TangentialKind::mindlin;

struct Ref {
  std::vector<real_t> x, y;
};

// One series of a reference file: rows "series,x,y", '#' lines are comments.
Ref load_ref(const std::string& file, const std::string& series) {
  std::ifstream in(std::string(GRANUM_VERIFY_DATA_DIR) + "/" + file);
  EXPECT_TRUE(in.good()) << file;
  Ref r;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string name, a, b;
    std::getline(ss, name, ',');
    std::getline(ss, a, ',');
    std::getline(ss, b, ',');
    if (name != series) continue;
    r.x.push_back(std::stod(a));
    r.y.push_back(std::stod(b));
  }
  EXPECT_FALSE(r.x.empty()) << file << " " << series;
  return r;
}

struct Err {
  real_t mean = 0, max = 0;
};

Err error(const std::vector<real_t>& y, const Ref& r) {
  real_t sum_d = 0, sum_r = 0, max_d = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const real_t d = std::fabs(y[i] - r.y[i]);
    sum_d += d;
    sum_r += std::fabs(r.y[i]);
    max_d = std::max(max_d, d);
  }
  return {sum_d / sum_r, max_d / (sum_r / static_cast<real_t>(y.size()))};
}

// The error over the published points with x <= x_max only.
Err error_up_to(const std::vector<real_t>& y, const Ref& r, real_t x_max) {
  Ref part;
  std::vector<real_t> yp;
  for (std::size_t i = 0; i < y.size(); ++i)
    if (r.x[i] <= x_max) {
      part.x.push_back(r.x[i]);
      part.y.push_back(r.y[i]);
      yp.push_back(y[i]);
    }
  return error(yp, part);
}

// Tests 6 and 7 are compared in full and, asserted, up to the end of the microslip peak (x <=
// kMicroslipEnd, the published points 0.18 .. 2.09): gross sliding, the slip onset and the peak.
// The published stick branch beyond it cannot be matched by one law for both materials: see
// Test6StickBranchDependsOnPoissonRatioOnly.
constexpr real_t kMicroslipEnd = 2.1;

void report(const char* test, const char* series, TangentialKind m, const Ref& r, const std::vector<real_t>& y,
            const Err& e) {
  std::printf("[chung-ooi %s] %-12s %-16s mean error %6.2f %%  largest %6.2f %%\n", test, series,
              contact::to_string(m).c_str(), 100 * e.mean, 100 * e.max);
  for (std::size_t i = 0; i < y.size(); ++i)
    std::printf("[chung-ooi %s]     x %9.4f  published %+9.4f  granum %+9.4f\n", test, r.x[i], r.y[i], y[i]);
}

app::CaseConfig load(const char* name) {
  return app::load_case(std::string(GRANUM_EXAMPLES_DIR) + "/chung-ooi/" + name);
}

void set_material(app::CaseConfig& c, real_t E, real_t nu, real_t rho) {
  c.materials.at(0).m.E = E;
  c.materials.at(0).m.nu = nu;
  c.materials.at(0).m.density = rho;
}

struct Body {
  Vec3 v, w;
};
struct Outcome {
  Body a, b;  // particle 0 and (two-sphere cases) particle 1, after the contact
};

Outcome run(app::CaseConfig c, TangentialKind model) {
  c.law.tangential = model;
  app::BuiltCase built = app::build_case(c);
  test::run_impact(*built.sim, 400000);
  const auto& p = built.sim->particles();
  Outcome o;
  o.a = {p.v[static_cast<std::size_t>(p.slot_of(0))], p.omega[static_cast<std::size_t>(p.slot_of(0))]};
  if (p.size() > 1)
    o.b = {p.v[static_cast<std::size_t>(p.slot_of(1))], p.omega[static_cast<std::size_t>(p.slot_of(1))]};
  return o;
}

// ---- Test 4 ---------------------------------------------------------------------------------
TEST(ChungOoi, Test4ObliqueImpactOnPlane) {
  const real_t V = 3.9, mu = 0.092, e = 0.98, R = 0.0025;
  const app::CaseConfig base = load("alumina-oblique.toml");
  struct Mat {
    const char* name;
    real_t E, nu, rho;
  };
  for (const Mat& mat : {Mat{"alumina", 3.8e11, 0.23, 4000}, Mat{"al_alloy", 7.0e10, 0.33, 2700}}) {
    const Ref et_ref = load_ref("chung_ooi_test4.csv", std::string("et_") + mat.name);
    const bool alumina = std::string(mat.name) == "alumina";
    const Ref w_ref = alumina ? load_ref("chung_ooi_test4.csv", "omega_alumina") : Ref{};
    for (TangentialKind model : kModels) {
      std::vector<real_t> et;
      real_t worst_slide = 0;
      for (std::size_t i = 0; i < et_ref.x.size(); ++i) {
        const real_t th = et_ref.x[i] * pi / 180, vt = V * std::sin(th), vn = V * std::cos(th);
        app::CaseConfig c = base;
        set_material(c, mat.E, mat.nu, mat.rho);
        c.sources.at(0).velocity = {vt, 0, -vn};
        const Outcome o = run(c, model);
        et.push_back(o.a.v.x / vt);
        if (model == kRecommended) {
          EXPECT_NEAR(o.a.v.z / vn, e, 0.005 * e) << mat.name << " theta " << et_ref.x[i];
        }
        if (et_ref.x[i] >= 45) {  // gross sliding: rigid-body impulse ratio mu
          const real_t et_rb = 1 - mu * (1 + e) / std::tan(th), w_rb = 2.5 * mu * (1 + e) * vn / R;
          worst_slide = std::max({worst_slide, std::fabs(et.back() / et_rb - 1), std::fabs(o.a.w.y / w_rb - 1)});
        }
      }
      const Err ee = error(et, et_ref);
      report("4", (std::string("e_t ") + mat.name).c_str(), model, et_ref, et, ee);
      std::printf("[chung-ooi 4] %-12s %-16s gross sliding (theta >= 45): largest deviation from rigid body %.3f %%\n",
                  mat.name, contact::to_string(model).c_str(), 100 * worst_slide);
      if (model == kRecommended) {
        EXPECT_LE(ee.mean, 0.05) << mat.name;
        EXPECT_LE(worst_slide, 0.005) << mat.name;
      }
      if (alumina) {  // the spin at the angles of its own published curve
        std::vector<real_t> ws;
        for (real_t deg : w_ref.x) {
          const real_t th = deg * pi / 180;
          app::CaseConfig c = base;
          c.sources.at(0).velocity = {V * std::sin(th), 0, -V * std::cos(th)};
          ws.push_back(-run(c, model).a.w.y);  // the paper's sign
        }
        const Err ew = error(ws, w_ref);
        report("4", "omega'", model, w_ref, ws, ew);
        if (model == kRecommended) {
          EXPECT_LE(ew.mean, 0.05);
        }
      }
    }
  }
}

// ---- Test 5 ---------------------------------------------------------------------------------
// Reported per model, not asserted against 5 %: the issue notes the published curve may not agree
// with Test 4 once both are in the same variables; only the sliding plateau -2.5 (1 + e) = -5
// (rigid body) is asserted.
TEST(ChungOoi, Test5ConstantNormalSpeedOnPlane) {
  const real_t vn = 5, mu = 0.3, R = 0.10;
  const app::CaseConfig base = load("steel-oblique.toml");
  struct Mat {
    const char* name;
    real_t E, nu, rho;
  };
  for (const Mat& mat : {Mat{"steel", 2.0e11, 0.3, 7800}, Mat{"polyethylene", 1.0e9, 0.4, 1400}}) {
    const Ref ref = load_ref("chung_ooi_test5.csv", mat.name);
    for (TangentialKind model : kModels) {
      std::vector<real_t> y;
      for (std::size_t i = 0; i < ref.x.size(); ++i) {
        app::CaseConfig c = base;
        set_material(c, mat.E, mat.nu, mat.rho);
        c.sources.at(0).velocity = {ref.x[i] * mu * vn, 0, -vn};
        const Outcome o = run(c, model);
        y.push_back(-R * o.a.w.y / (mu * vn));
        // the plateau for steel only: polyethylene's overlap (delta/R = 2.7 %) shortens the
        // lever arm R - delta/2 by 1.3 %, and the published plateau is 0.7 % low too
        if (model == kRecommended && ref.x[i] >= 6 && std::string(mat.name) == "steel") {
          EXPECT_NEAR(y.back(), -5.0, 0.005 * 5) << mat.name;
        }
      }
      report("5", mat.name, model, ref, y, error(y, ref));
    }
  }
  // Test 4's published spin (alumina, mu4 = 0.092, R4 = 2.5 mm, |v| = 3.9 m/s) in Test 5's
  // variables, x = tan(theta) / mu4 and y = R4 omega' / (mu4 v_n), next to Test 5's steel curve
  // interpolated at that x: the two published curves disagree in the microslip range.
  const Ref w4 = load_ref("chung_ooi_test4.csv", "omega_alumina"), steel = load_ref("chung_ooi_test5.csv", "steel");
  for (std::size_t i = 0; i < w4.x.size(); ++i) {
    const real_t th = w4.x[i] * pi / 180, x = std::tan(th) / 0.092, y = 0.0025 * w4.y[i] / (0.092 * 3.9 * std::cos(th));
    std::size_t k = 1;
    while (k + 1 < steel.x.size() && steel.x[k] < x) ++k;
    const real_t f = (x - steel.x[k - 1]) / (steel.x[k] - steel.x[k - 1]);
    const real_t y5 = x > steel.x.back() ? steel.y.back() : steel.y[k - 1] + f * (steel.y[k] - steel.y[k - 1]);
    std::printf("[chung-ooi 5] Test 4 in Test 5's variables: x %6.3f  Test 4 (alumina) %+7.3f  Test 5 (steel) %+7.3f\n",
                x, y, y5);
  }
}

// ---- Test 6 ---------------------------------------------------------------------------------
TEST(ChungOoi, Test6SpinningSphereOnPlane) {
  const real_t mu = 0.4, e = 0.5, vn = 0.2, R = 0.10;
  const app::CaseConfig base = load("al-spin.toml");
  struct Mat {
    const char* name;
    real_t E, nu, rho;
  };
  for (const Mat& mat : {Mat{"al_alloy", 7.0e10, 0.33, 2700}, Mat{"nylon", 2.5e9, 0.4, 1000}}) {
    const Ref ref = load_ref("chung_ooi_test6.csv", mat.name);
    for (TangentialKind model : kModels) {
      std::vector<real_t> beta;
      for (std::size_t i = 0; i < ref.x.size(); ++i) {
        const real_t x = ref.x[i], w0 = 3.5 * mu * (1 + e) * vn / (x * R);
        app::CaseConfig c = base;
        set_material(c, mat.E, mat.nu, mat.rho);
        c.sources.at(0).angular_velocity = {0, w0, 0};
        const Outcome o = run(c, model);
        const real_t vc0 = -R * w0, vc1 = o.a.v.x - R * o.a.w.y;
        beta.push_back(-vc1 / vc0);
        if (model == kDefault && x >= 4.5) {
          EXPECT_LT(beta.back(), 0) << mat.name << " x " << x;  // stick branch
        }
        if (model != kRecommended) continue;
        EXPECT_NEAR(o.a.v.z / vn, e, 0.005 * e) << mat.name << " x " << x;
        if (x <= 0.6) {
          EXPECT_NEAR((beta.back() + 1) / x, 1.0, 0.005) << mat.name << " x " << x;  // sliding
        }
      }
      report("6", mat.name, model, ref, beta, error(beta, ref));
      const Err part = error_up_to(beta, ref, kMicroslipEnd);
      std::printf("[chung-ooi 6] %-12s %-16s x <= %g: mean error %6.2f %%  largest %6.2f %%\n", mat.name,
                  contact::to_string(model).c_str(), kMicroslipEnd, 100 * part.mean, 100 * part.max);
      if (model == kRecommended) {
        EXPECT_LE(part.mean, 0.05) << mat.name;
      }
    }
  }
}

// The normalised outcome of a Hertz-Mindlin impact depends on Poisson's ratio, e and mu only:
// scaling E and rho at fixed v_n scales the overlap and the contact time, not beta (the equations
// of motion in delta / delta_max and t / t_c have no other parameter). Asserted: nylon's E and rho
// with Al alloy's nu give Al alloy's beta within 1 % + 5e-4 (the rest: the case's fixed dt resolves the
// longer nylon contact finer). So the published Al alloy and nylon curves may differ through nu
// alone; printed: how much nylon's nu moves each model's beta.
TEST(ChungOoi, Test6DependsOnPoissonRatioOnly) {
  const real_t mu = 0.4, e = 0.5, vn = 0.2, R = 0.10;
  const app::CaseConfig base = load("al-spin.toml");
  for (TangentialKind model : kModels)
    for (real_t x : {0.55, 1.45, 4.5, 24.0}) {
      const real_t w0 = 3.5 * mu * (1 + e) * vn / (x * R);
      auto beta = [&](real_t E, real_t nu, real_t rho) {
        app::CaseConfig c = base;
        set_material(c, E, nu, rho);
        c.sources.at(0).angular_velocity = {0, w0, 0};
        const Outcome o = run(c, model);
        return -(o.a.v.x - R * o.a.w.y) / (-R * w0);
      };
      const real_t b_al = beta(7.0e10, 0.33, 2700), b_scaled = beta(2.5e9, 0.33, 1000), b_ny = beta(2.5e9, 0.4, 1000);
      EXPECT_NEAR(b_scaled, b_al, 0.01 * std::fabs(b_al) + 5e-4) << contact::to_string(model) << " x " << x;
      std::printf(
          "[chung-ooi 6 scaling] %-16s x %5.2f  beta: Al alloy %+8.4f, nylon's E and rho with nu 0.33 "
          "%+8.4f, nylon %+8.4f\n",
          contact::to_string(model).c_str(), x, b_al, b_scaled, b_ny);
    }
}

// ---- Test 7 ---------------------------------------------------------------------------------
TEST(ChungOoi, Test7TwoIdenticalSpinningSpheres) {
  const real_t mu = 0.4, e = 0.5, vn = 0.2, R = 0.10;
  const app::CaseConfig base = load("al-al-spin.toml");
  // opposite spins: the contact points move together, no tangential force (exact)
  for (TangentialKind model : kModels)
    for (real_t w0 : {1.0, 10.0, 40.0}) {
      app::CaseConfig c = base;
      c.sources.at(0).angular_velocity = {0, w0, 0};
      c.sources.at(1).angular_velocity = {0, -w0, 0};
      const Outcome o = run(c, model);
      EXPECT_NEAR(o.a.w.y / w0, 1.0, 1e-12) << contact::to_string(model);
      EXPECT_NEAR(o.b.w.y / -w0, 1.0, 1e-12) << contact::to_string(model);
      EXPECT_LT(std::fabs(o.a.v.x) + std::fabs(o.b.v.x), 1e-12 * vn) << contact::to_string(model);
      EXPECT_NEAR(o.a.v.z / vn, e, 0.005 * e) << contact::to_string(model);
    }
  // equal spins: relative sliding 2 R w0 at relative approach 2 vn, on the Test 6 Al alloy curve
  const Ref ref = load_ref("chung_ooi_test6.csv", "al_alloy");
  for (TangentialKind model : kModels) {
    std::vector<real_t> beta;
    for (std::size_t i = 0; i < ref.x.size(); ++i) {
      const real_t x = ref.x[i], w0 = 3.5 * mu * (1 + e) * (2 * vn) / (x * 2 * R);
      app::CaseConfig c = base;
      c.sources.at(0).angular_velocity = {0, w0, 0};
      c.sources.at(1).angular_velocity = {0, w0, 0};
      const Outcome o = run(c, model);
      const real_t vc0 = -2 * R * w0;
      const real_t vc1 = (o.a.v.x - R * o.a.w.y) - (o.b.v.x + R * o.b.w.y);
      beta.push_back(-vc1 / vc0);
      if (model == kDefault && x >= 4.5) {
        EXPECT_LT(beta.back(), 0) << " x " << x;
      }
      if (model == kRecommended && x <= 0.6) {
        EXPECT_NEAR((beta.back() + 1) / x, 1.0, 0.005) << " x " << x;
      }
    }
    report("7", "al-al", model, ref, beta, error(beta, ref));
    const Err part = error_up_to(beta, ref, kMicroslipEnd);
    std::printf("[chung-ooi 7] al-al        %-16s x <= %g: mean error %6.2f %%  largest %6.2f %%\n",
                contact::to_string(model).c_str(), kMicroslipEnd, 100 * part.mean, 100 * part.max);
    if (model == kRecommended) {
      EXPECT_LE(part.mean, 0.05);
    }
  }
}

// ---- Test 8 ---------------------------------------------------------------------------------
TEST(ChungOoi, Test8SmallSphereOnLargeSphere) {
  const real_t mu = 0.4, e = 0.5, vn = 0.2, R1 = 0.10, R2 = 0.20;
  const app::CaseConfig base = load("al-sphere-spin.toml");
  const Ref ref = load_ref("chung_ooi_test8.csv", "two_spheres");
  for (TangentialKind model : kModels) {
    std::vector<real_t> y;
    for (std::size_t i = 0; i < ref.x.size(); ++i) {
      const real_t tan_in = ref.x[i], w0 = tan_in * vn / R1;
      app::CaseConfig c = base;
      c.sources.at(0).angular_velocity = {0, w0, 0};
      const Outcome o = run(c, model);
      const real_t vc0 = -R1 * w0;  // relative: sphere 1's contact point minus sphere 2's
      const real_t vc1 = (o.a.v.x - R1 * o.a.w.y) - (o.b.v.x + R2 * o.b.w.y), vn1 = o.a.v.z - o.b.v.z;
      y.push_back(-vc1 / vn1);  // the sense of v_ct positive: gross sliding (tan - 2.1) / e
      const real_t x = 3.5 * mu * (1 + e) / tan_in, beta = -vc1 / vc0;
      if (model == kDefault && x >= 4.5) {
        EXPECT_LT(beta, 0) << " tan " << tan_in;
      }
      if (model != kRecommended) continue;
      EXPECT_NEAR(vn1 / vn, e, 0.005 * e) << " tan " << tan_in;
      if (x <= 0.6) {
        EXPECT_NEAR((beta + 1) / x, 1.0, 0.005) << " tan " << tan_in;
      }
    }
    const Err err = error(y, ref);
    report("8", "al-al", model, ref, y, err);
    if (model == kRecommended) {
      EXPECT_LE(err.mean, 0.05);
    }
  }
}

}  // namespace
