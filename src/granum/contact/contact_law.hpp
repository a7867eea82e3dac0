// ContactLaw: one slot per sub-model, each chosen by name in the case file.
//
//   normal:     linear | hertz                 (normal/)
//   damping:    none | viscous | tsuji | edem  (damping/) -- sets gamma per pair, c = gamma sqrt(m* S)
//   tangential: linear | mindlin | mindlin_rescale | thornton_yin   (tangential/)
//   rolling:    none | cdt | epsd              (rolling/)
// Presets: `hertz_mindlin` = hertz + tsuji + mindlin + cdt (the sand paper, Amšiejus et al. 2010,
// The Baltic Journal of Road and Bridge Engineering; EDEM's default) and `linear` = linear +
// viscous + linear + none (the granule paper, Müller & Tomas 2014, Particuology; PFC's linear
// model). Full references: docs/references.md.
//
// The force on a contact, for every combination (docs/models/):
//   F_n = F_n,el(delta) - gamma sqrt(m* S_n) (v_rel . n)            along n, on i
//   limit_damping: F_n <- max(F_n, 0), and the Coulomb cap reads N = F_n; otherwise N = |F_n|
//   F_t = tangential model with Coulomb cap |F_t| <= mu N (tangential/*.hpp)
//   T_i = -R_i' n x F_t + M_r,   T_j = -R_j' n x F_t - M_r
// evaluate() is instantiated per combination (24 of them) so the loop over contacts, written once
// in sim/contact_forces.cpp, makes no virtual call; the damping slot only changes gamma.
#pragma once
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "granum/contact/geometry.hpp"
#include "granum/contact/normal/hertz.hpp"
#include "granum/contact/normal/linear_spring.hpp"
#include "granum/contact/rolling/cdt.hpp"
#include "granum/contact/rolling/epsd.hpp"
#include "granum/contact/rolling/none.hpp"
#include "granum/contact/tangential/linear_history.hpp"
#include "granum/contact/tangential/mindlin.hpp"
#include "granum/contact/tangential/mindlin_rescale.hpp"
#include "granum/contact/tangential/thornton_yin.hpp"

namespace granum::contact {

enum class NormalKind { linear, hertz };
enum class DampingKind { none, viscous, tsuji, edem };
enum class TangentialKind { linear, mindlin, mindlin_rescale, thornton_yin };
enum class RollingKind { none, cdt, epsd };

struct ContactLawConfig {
  NormalKind normal = NormalKind::hertz;
  DampingKind damping = DampingKind::tsuji;
  TangentialKind tangential = TangentialKind::mindlin;
  RollingKind rolling = RollingKind::cdt;
  // Clip the total normal force at 0 (no attraction from the dashpot at the end of a contact) and
  // cap friction with the clipped force (LAMMPS' limit_damping; docs/models/damping-limit.md).
  bool limit_damping = false;

  static ContactLawConfig preset(const std::string& name);  // throws std::invalid_argument
};

// Names accepted in each slot, for parsing and messages.
const std::vector<std::string>& normal_names();
const std::vector<std::string>& damping_names();
const std::vector<std::string>& tangential_names();
const std::vector<std::string>& rolling_names();
const std::vector<std::string>& preset_names();
NormalKind parse_normal(const std::string& s);  // these throw std::invalid_argument
DampingKind parse_damping(const std::string& s);
TangentialKind parse_tangential(const std::string& s);
RollingKind parse_rolling(const std::string& s);
std::string to_string(NormalKind k);
std::string to_string(DampingKind k);
std::string to_string(TangentialKind k);
std::string to_string(RollingKind k);

// Fills p.gamma (and p.limit_damping) for the configured damping and normal model; with
// limit_damping the tsuji calibration is done for the clipped force, so e stays exact.
void prepare_pair(const ContactLawConfig& cfg, state::PairParams& p);

template <class Normal, class Tangential, class Rolling>
struct Law {
  using normal_model = Normal;
  using tangential_model = Tangential;
  // History parts beyond xi that the models read or write (the rows store only those,
  // sim/contact_table.hpp): the elastic rolling torque (epsd) and the incremental tangential state
  // (mindlin_rescale, thornton_yin). True unless the model is one known not to use it, so that a
  // new model keeps its whole history by default.
  static constexpr bool keeps_roll = !std::is_same_v<Rolling, NoRolling> && !std::is_same_v<Rolling, CdtRolling>;
  static constexpr bool keeps_state =
      !std::is_same_v<Tangential, LinearTangential> && !std::is_same_v<Tangential, MindlinTangential>;
  // Force and torques on a touching pair (g.delta > 0); h is updated. No exception, no allocation.
  GRANUM_INLINE static ContactForce evaluate(const ContactGeometry& g, const state::PairParams& p, ContactHistory& h,
                                             real_t dt) {
    const NormalResult nr = Normal::evaluate(g, p);
    const real_t v_n = dot(g.v_rel, g.n);
    real_t f_n = nr.f_el - p.gamma * std::sqrt(g.m_eff * nr.s_n) * v_n;
    if (p.limit_damping && f_n < 0) f_n = 0;
    const Vec3 v_t = g.v_rel - v_n * g.n;
    rotate_into_plane(h.xi, g.n);
    const Vec3 f_t = Tangential::force(nr, g, p, h, v_t, std::fabs(f_n), dt);
    const Vec3 m_r = Rolling::torque(g, p, h, nr, f_n, dt);
    const Vec3 nxf = cross(g.n, f_t);
    ContactForce out;
    out.f = f_n * g.n + f_t;
    out.t_i = -g.lever_i * nxf + m_r;
    out.t_j = -g.lever_j * nxf - m_r;
    out.f_n_el = nr.f_el;
    return out;
  }
};

// Calls fn.template operator()<Law<...>>() for the configured combination.
template <class Fn>
decltype(auto) dispatch(const ContactLawConfig& c, Fn&& fn) {
  auto with_rolling = [&]<class N, class T>() -> decltype(auto) {
    switch (c.rolling) {
      case RollingKind::cdt:
        return fn.template operator()<Law<N, T, CdtRolling>>();
      case RollingKind::epsd:
        return fn.template operator()<Law<N, T, EpsdRolling>>();
      default:
        return fn.template operator()<Law<N, T, NoRolling>>();
    }
  };
  auto with_tangential = [&]<class N>() -> decltype(auto) {
    switch (c.tangential) {
      case TangentialKind::mindlin:
        return with_rolling.template operator()<N, MindlinTangential>();
      case TangentialKind::mindlin_rescale:
        return with_rolling.template operator()<N, MindlinRescaleTangential>();
      case TangentialKind::thornton_yin:
        return with_rolling.template operator()<N, ThorntonYinTangential>();
      default:
        return with_rolling.template operator()<N, LinearTangential>();
    }
  };
  if (c.normal == NormalKind::hertz) return with_tangential.template operator()<Hertz>();
  return with_tangential.template operator()<LinearSpring>();
}

}  // namespace granum::contact
