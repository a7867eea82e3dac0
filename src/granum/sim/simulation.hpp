// Simulation: owns the whole state of one run and advances it by one time step (step()).
// No globals; protocols and outputs act on it through this interface.
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "granum/contact/contact_law.hpp"
#include "granum/core/domain.hpp"
#include "granum/core/team.hpp"
#include "granum/neighbor/neighbor_list.hpp"
#include "granum/parallel/comm.hpp"
#include "granum/parallel/halo.hpp"
#include "granum/parallel/slabs.hpp"
#include "granum/sim/bond_table.hpp"
#include "granum/sim/contact_table.hpp"
#include "granum/sim/drift_kernel_simd.hpp"
#include "granum/sim/phase_times.hpp"
#include "granum/state/material.hpp"
#include "granum/state/particle_store.hpp"
#include "granum/walls/wall.hpp"

namespace granum::sim {

// The blow-up message of a decomposed run's rank whose own grains are fine (Simulation::step).
inline constexpr const char* kOtherRankBlewUp = "a grain of another rank blew up";

struct SimulationConfig {
  contact::ContactLawConfig law;
  Domain domain;
  Vec3 gravity{0, 0, -9.81};     // [m/s^2]
  real_t dt = 0;                 // [s], > 0
  real_t skin = 0;               // neighbour skin [m]; 0 means 0.1 * d_min at setup
  real_t local_damping = 0;      // alpha of PFC local non-viscous damping [-], in [0, 1)
  real_t max_overlap = 0.1;      // blow-up when delta / min(R_i, R_j) exceeds this [-]
  real_t max_step_travel = 0.1;  // blow-up when |v| dt exceeds this fraction of R_min [-]
  int reorder_every = 20;        // sort the store by cell every this many rebuilds (0: never)
  // With fewer grains the step's loops run on the calling thread alone. Handing a loop to the team
  // (core/team.hpp) costs about a microsecond, but on a small case the data a thread must read
  // from the other core's cache can cost more than its half of the work saves: on the 2-core
  // machine of 2026-12-17 a second thread made the 500-grain demo 1.3-1.5x slower; on that of
  // 2026-12-25, with this at 100 and spinning workers, 1.43x faster in the morning and 1.65x
  // slower in the afternoon (bench/README.md): it depends on where the virtual machine's cores
  // are. Tests of thread-count independence set 0.
  std::size_t parallel_min = 2048;
  // The vector kernels: pair and wall rows where the law has one (sim/pair_kernel_simd.hpp) and
  // the first half step (drift_kernel_simd.hpp); bitwise the results of the scalar loops, which
  // tests compare them with (false runs the scalar loops, as GRANUM_SIMD=off does).
  bool simd = true;
  // A decomposed run (set_comm) cuts its slabs anew at a rebuild when the largest rank's cost
  // exceeds the mean by this factor [-], >= 1 (parallel/slabs.hpp).
  real_t rebalance_threshold = 1.1;
};

// Where a decomposed run stands (sim/decomposition.cpp): its slabs, the imbalance at the last
// rebuild (largest rank cost over the mean) and how often the slabs were cut.
// A touching grain-wall row of a decomposed run, with what the wall measurements read of its grain
// (measure/wall_load.hpp, protocol/pressure_servo.hpp): gathered from every rank each step.
struct WallRow {
  int w = 0;
  ident_t id = -1;
  Vec3 f, torque;                            // force on the grain [N]; its term of the wall's torque [N m]
  real_t normal = 0;                         // f . n, n the wall's normal at the grain [N]
  real_t overlap = 0, radius = 0, mass = 0;  // [m], [m], [kg]
  int material = 0;
};

struct DecompositionState {
  int ranks = 1;
  parallel::Slabs slabs;
  double imbalance = 1;
  double halo_width = 0;  // [m]
  std::int64_t rebalances = 0;
  std::int64_t migrated = 0;  // grains that left this rank, all rebuilds together
  std::int64_t ghosts = 0;    // this rank's ghosts at the last rebuild
};

struct Diagnostics {
  std::int64_t rebuilds = 0;
  real_t max_overlap_ratio = 0;  // max delta / min(R_i, R_j) over contacts, last step
};

// The critical step of a packing (Simulation::critical_step): dt_crit [s] (+inf: nothing touches),
// the grain that sets it, its spring count (contacts + bonds), whether its rotation sets it, and
// the mean spring count per grain.
struct CriticalStep {
  real_t dt = 0;
  ident_t id = -1;
  int springs = 0;
  bool rotational = false;
  real_t mean_springs = 0;
};

class Simulation {
 public:
  Simulation(state::MaterialTable materials, SimulationConfig cfg);

  state::ParticleStore& particles() { return p_; }
  const state::ParticleStore& particles() const { return p_; }
  const state::MaterialTable& materials() const { return materials_; }
  const SimulationConfig& config() const { return cfg_; }
  std::vector<walls::Wall>& walls() { return walls_; }
  const std::vector<walls::Wall>& walls() const { return walls_; }
  int add_wall(const walls::Wall& w);

  // Adds a grain; invalidates the neighbour list. Returns its id.
  ident_t add_particle(const state::ParticleInit& init);
  void remove_particles(const std::vector<ident_t>& ids);

  // Forces the next step to rebuild the neighbour list (after grains were moved by hand).
  void invalidate_neighbors() { need_rebuild_ = true; }

  // Runs this simulation as one rank of a decomposed run over `comm` (docs/parallel.md). Every rank
  // has built the same simulation (grains, walls, bonds, histories); each keeps one block of the
  // grains, and the first rebuild cuts balanced slabs and moves every grain to its owner. From then
  // on every rank makes the same calls with the same arguments (a grain added or removed, a wall,
  // a force), and each applies what concerns its own grains. One rank (or nullptr) is the serial
  // run. The caller keeps comm alive.
  void set_comm(parallel::Comm* comm);
  bool decomposed() const { return comm_ != nullptr && comm_->size() > 1; }
  const DecompositionState& decomposition() const { return dec_; }
  // In a decomposed run, the touching wall rows of all ranks in (wall, id) order, as of the last
  // force evaluation (empty in a serial run: its rows are wall_contacts()).
  const std::vector<WallRow>& all_wall_rows() const { return all_wall_rows_; }
  // One serial Simulation with every rank's grains (slots in id order), the touching contact and
  // wall rows with their forces and histories, the bonds, walls, clock and diagnostics
  // (sim/replica.cpp): what outputs, checkpoints and measurements read. Collective in a
  // decomposed run (every rank gets the same replica); a copy of this run otherwise.
  std::unique_ptr<Simulation> replica() const;

  void step();
  void run(std::int64_t steps) {
    for (std::int64_t k = 0; k < steps; ++k) step();
  }

  real_t time() const { return time_; }
  // Counts the changes of the state (steps, force evaluations, grains added or removed): a copy
  // taken at one revision (a replica) is current while the revision is the same.
  std::int64_t revision() const { return revision_; }
  std::int64_t step_count() const { return step_; }
  real_t dt() const { return cfg_.dt; }
  void set_dt(real_t dt) {
    cfg_.dt = dt;
    ++revision_;
  }
  void set_time(real_t t, std::int64_t step) {
    time_ = t;
    step_ = step;
  }
  real_t skin() const { return skin_; }
  void set_gravity(const Vec3& g) {
    cfg_.gravity = g;
    ++revision_;  // a replica holds the configuration
  }

  // Pair parameters of two materials as the contact law uses them (gamma set).
  const state::PairParams& pair(int ma, int mb) const {
    return pairs_[static_cast<std::size_t>(ma * materials_.size() + mb)];
  }
  const state::PairParams& wall_pair(int wall, int m) const {
    return wall_pairs_[static_cast<std::size_t>(wall * materials_.size() + m)];
  }

  // Reductions in id order, so that they are bitwise reproducible. In a decomposed run they are
  // over all ranks, with the serial bits, and collective: every rank calls them.
  std::int64_t grain_count() const;    // the grains of the run (particles().n_owned(): this rank's)
  real_t kinetic_energy() const;       // translational [J]
  real_t rotational_energy() const;    // [J]
  real_t max_speed() const;            // [m/s]
  std::int64_t contact_count() const;  // touching particle-particle pairs
  std::int64_t wall_contact_count() const;
  real_t coordination_number() const;  // 2 * pair contacts / N (walls not counted)

  // Rayleigh step of the current grains [s] (0 when there are none).
  real_t rayleigh_step() const;
  // Critical step of the current packing from every touching contact and intact bond in parallel
  // (sim/critical_step.cpp): the bound that counts bonds and coordination. critical_step()
  // evaluates the forces first when they are stale (as the next step would); rows_critical_step()
  // reads the rows of the last evaluation as they are (a blow-up report), in one process: a
  // decomposed run's critical_step() reads its replica.
  CriticalStep critical_step();
  CriticalStep rows_critical_step() const;

  // The overlap of pair row r at the current positions [m]: delta = R_i + R_j - |x_i - x_j|
  // (contact::pair_geometry), 0 unless the row touches. After a step, the one its forces used.
  // i: the row's first slot, where the caller has it (PairContacts::first_grains).
  real_t pair_overlap(std::size_t r) const { return pc_.touching[r] ? pair_overlap(r, pc_.i_of(r)) : 0; }
  real_t pair_overlap(std::size_t r, index_t i_slot) const {
    if (!pc_.touching[r]) return 0;
    const auto i = static_cast<std::size_t>(i_slot), j = static_cast<std::size_t>(pc_.j[r]);
    return p_.radius[i] + p_.radius[j] - std::sqrt(norm2(cfg_.domain.separation(p_.x[j], p_.x[i])));
  }
  const PairContacts& pair_contacts() const { return pc_; }
  PairContacts& pair_contacts() { return pc_; }
  const WallContacts& wall_contacts() const { return wc_; }
  WallContacts& wall_contacts() { return wc_; }
  const Diagnostics& diagnostics() const { return diag_; }
  // Wall-clock time of each phase of step() in this process (sim/phase_times.hpp).
  const PhaseTimes& phase_times() const { return times_; }

  // Contact histories keyed by ids, for checkpoints; restore before the first step.
  struct SavedPairHistory {
    ident_t a, b;
    contact::ContactHistory h;
  };
  struct SavedWallHistory {
    ident_t a;
    int w;
    contact::ContactHistory h;
  };
  std::vector<SavedPairHistory> saved_pair_history() const;
  std::vector<SavedWallHistory> saved_wall_history() const;
  void restore_history(std::vector<SavedPairHistory> pairs, std::vector<SavedWallHistory> walls);

  // Parallel bonds (sim/bond_forces.cpp, contact/bond/parallel_bond.hpp). Bonds every pair of
  // owned grains whose surface gap is <= gap_tolerance [m] (touching and overlapping pairs too)
  // and that has no bond row yet (a bond, once broken, is never re-created). The new bonds are
  // force- and moment-free. Returns the number created. Throws std::invalid_argument on bad
  // parameters. Collective in a decomposed run: the search runs over every rank's grains
  // (sim/decomposition.cpp) and makes the serial run's bonds.
  std::int64_t create_bonds(const BondParams& params, real_t gap_tolerance);
  const BondTable& bonds() const { return bonds_; }
  BondCounts bond_counts() const;
  real_t bond_energy() const;  // elastic energy stored in intact bonds [J], summed in table order
  // Bond table from a checkpoint (rows as saved); slots are resolved at the next rebuild.
  void restore_bonds(BondTable t);

  // A constant external force [N] on one grain, added in gather() before local damping (a load
  // applied by a test or protocol). A zero force removes it.
  void set_external_force(ident_t id, const Vec3& f);

  // Evaluates forces for the current state without moving anything (needed once before the first
  // step; step() calls it by itself).
  void compute_forces();
  // The instruction set the pair rows are evaluated with: the vector kernel's target (e.g. "AVX3",
  // "AVX2") or "scalar" (the law has no vector kernel, or it is off; sim/pair_kernel_simd.hpp).
  const char* pair_kernel() const;

 private:
  // Pair parameters, radii, skin, team; the pair parameters copied from `like` (a prepared run of the
  // same materials and walls) when given.
  void prepare(const Simulation* like = nullptr);
  void prepare_pairs();
  void rebuild();
  void keep_positions();  // x_at_rebuild_ or x_at_rebuild_f_
  void split_shares();
  void update_walls();
  real_t first_half();  // returns the largest displacement since the last rebuild [m]
  bool neighbor_update_due(real_t moved) const;
  void pair_forces();
  void wall_forces();
  void bond_forces(bool increment);              // increment: advance the bonds over dt (else only rotate)
  void resolve_bonds(bool mark_removed = true);  // slots of bond rows and external forces, gather lists
  void gather(bool kick);                        // kick: and second_half (half kick, blow-up checks), in one pass
  void check_step(real_t vmax2, int bad);        // second_half's blow-up checks
  // The loops of a step share out when the case has parallel_min grains (all or none of them: a
  // thread should read what it wrote), else the caller runs them alone.
  std::size_t loop_min() const {
    return p_.n_owned() >= cfg_.parallel_min ? 0 : std::numeric_limits<std::size_t>::max();
  }
  // max over [0, n) of f(lo, hi) over the team's shares (exact: any thread count, same result)
  template <class F>
  real_t max_over(std::size_t n, const std::vector<std::size_t>& shares, F&& f) {
    return team_->reduce<real_t>(n, shares, loop_min(), real_t{0}, f, [](real_t a, real_t b) { return a < b ? b : a; });
  }
  [[noreturn]] void blow_up(const std::string& what) const;
  template <class F>
  real_t sum_in_id_order(F&& value) const;
  // A decomposed run (sim/decomposition.cpp): at a rebuild, the rows' histories and bonds sent to
  // the grains' new owners, migration, the store's reorder and the halo; each step, the ghosts'
  // motion, the rebuild decision, the wall totals and the blow-up checks over all ranks.
  void redistribute(bool reorder);
  void hold_rows_by_id();
  void remove_owned(
      const std::vector<ident_t>& ids,
      const std::vector<index_t>& slots);  // the touching rows' histories into the pending lists; the rows cleared
  void refresh_ghosts();
  void reduce_wall_totals();
  bool any_rank(bool mine);
  // Every slot, owned and ghost, in increasing id (the order the gather lists are filled in).
  void sort_all_by_id();
  index_t any_slot_of(ident_t id) const;  // owned or ghost slot of an id, or -1
  bool reports_bond(std::size_t r) const;
  std::int64_t create_bonds_on_ranks(const BondParams& params, real_t gap_tolerance);

  state::MaterialTable materials_;
  SimulationConfig cfg_;
  state::ParticleStore p_;
  std::vector<walls::Wall> walls_;
  std::vector<state::PairParams> pairs_;       // materials x materials
  std::vector<state::PairParams> wall_pairs_;  // per wall x materials
  std::vector<real_t> pair_table_simd_;        // pairs_ as the vector kernel reads them
  std::vector<real_t> wall_pair_table_simd_;   // wall_pairs_ likewise
  std::vector<real_t> wall_table_simd_;        // the walls' shapes and velocities, each step
  std::vector<real_t> props_simd_;             // per slot R, m, 1/I, each step (PairKernelRows::props)
  int uniform_material_ = -1;                  // the grains' one material at the last rebuild, or -1
  std::unique_ptr<Team> team_;                 // the step's threads, made by prepare()
  // The team's shares of grains, of equal estimated work (rows and contacts per grain), and of
  // the wall rows, split where the grain shares are (pair and wall rows are in order of their
  // first grain, so a grain share is also one of pair rows): a thread evaluates the rows of the
  // grains it moved and gathers them, so that their data stays in that core's cache. Set by
  // rebuild() (split_shares).
  std::vector<std::size_t> grain_at_, wall_at_;
  neighbor::CellList cells_;
  PairContacts pc_;
  WallContacts wc_;
  // The positions at the last rebuild, for the displacement test of first_half(): as floats about
  // x_ref_ (12 bytes a grain) when that loses at most skin/32 (x_ref_error_: the largest error),
  // else as doubles (rebuild()).
  std::vector<Vec3> x_at_rebuild_;
  std::vector<Vec3f> x_at_rebuild_f_;
  Vec3 x_ref_{};
  real_t x_ref_error_ = 0;
  bool displacement_tracked() const {
    return (x_at_rebuild_f_.empty() ? x_at_rebuild_.size() : x_at_rebuild_f_.size()) == p_.n_owned();
  }
  std::vector<Vec3> wall_at_rebuild_;
  Diagnostics diag_;
  PhaseTimes times_;
  real_t skin_ = 0;
  real_t r_min_ = 0;
  real_t time_ = 0;
  std::int64_t step_ = 0;
  std::int64_t revision_ = 0;
  bool prepared_ = false;
  bool need_rebuild_ = true;
  bool forces_valid_ = false;
  BondTable bonds_;
  std::vector<std::pair<ident_t, Vec3>> ext_by_id_;  // external forces, sorted by id
  std::vector<Vec3> ext_;                            // per slot; empty when there are none
  std::vector<SavedPairHistory> pending_pairs_;
  std::vector<SavedWallHistory> pending_walls_;
  bool pending_ = false;  // the next rebuild takes the histories from the pending lists, not the rows
  // A decomposed run's touching rows of owned first grains with their forces, held by id while the
  // rows are cleared (a grain added or removed here: hold_rows_by_id), for the replica; the pending
  // lists are their histories.
  struct HeldPair {
    ident_t a, b;
    Vec3 f, t_j;
    contact::ContactHistory h;
  };
  struct HeldWall {
    ident_t a;
    int w;
    Vec3 f, t, x_c;
    real_t overlap;
    contact::ContactHistory h;
  };
  std::vector<HeldPair> held_pairs_;
  std::vector<HeldWall> held_walls_;
  // decomposed run
  parallel::Comm* comm_ = nullptr;
  DecompositionState dec_;
  parallel::Halo halo_;
  bool slabs_cut_ = false;
  real_t r_max_ = 0;                       // largest radius of all ranks [m]
  real_t bond_reach_ = 0;                  // longest intact bond (centre distance) at its last evaluation [m]
  std::vector<index_t> all_by_id_;         // owned and ghost slots by id
  std::vector<WallRow> all_wall_rows_;     // decomposed: every rank's touching wall rows
  std::vector<std::uint8_t> bond_orphan_;  // per bond row: its first grain was removed here (this rank keeps it)
  std::vector<std::size_t> pair_at_;       // grain_at_ with the ghosts (rows of a ghost first grain) in the last share
};

}  // namespace granum::sim
