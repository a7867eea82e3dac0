// The granum command line (docs/cli.md): run, check, restart, calibrate, plot, keys, --version.
// Parsing only; the subcommands live in granum/app/commands.hpp and return the exit status.
#include <cstdio>
#include <cstdlib>
#include <string>

#include <CLI/CLI.hpp>

#include "granum/app/commands.hpp"
#include "granum/calibrate/calibrate.hpp"
#include "granum/calibrate/calibration_file.hpp"
#if defined(GRANUM_WITH_MPI)
#include <mpi.h>

#include "granum/parallel/mpi_comm.hpp"
#endif

// The ranks this process was started as one of (mpirun's environment: OpenMPI, or a PMI launcher),
// else 1: `granum run` then shares the case out among the ranks (docs/parallel.md).
static long launched_ranks() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* s = std::getenv(v)) {
      const long n = std::strtol(s, nullptr, 10);
      if (n > 1) return n;
    }
  return 1;
}

// This process's rank when started under mpirun (0 otherwise).
static long launched_rank() {
  for (const char* v : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"})
    if (const char* s = std::getenv(v)) return std::strtol(s, nullptr, 10);
  return 0;
}

int main(int argc, char** argv) {
  using namespace granum::app;
  CLI::App app{"granum " GRANUM_VERSION " - discrete element method for granular materials", "granum"};
  app.set_version_flag("--version", "granum " GRANUM_VERSION);
  app.require_subcommand(1);

  RunArgs a;
  for (int k = 0; k < argc; ++k) a.command_line += (k ? " " : "") + std::string(argv[k]);
  std::uint64_t seed = 0;

  auto* run = app.add_subcommand("run", "run a case file: its stages in order, outputs in --out DIR");
  run->add_option("CASE", a.case_path, "case file (TOML)")->required();
  run->add_option("--out,-o", a.out, "output folder (default: [output] dir, else runs/<case name>)");
  run->add_option("--threads,-j", a.threads, "OpenMP threads (default: [simulation] threads, else all)")
      ->check(CLI::Range(1, 4096));
  auto* seed_opt = run->add_option("--seed", seed, "random seed (replaces [simulation] seed)");
  run->add_option("--set", a.sets, "KEY=VALUE: change a case value, e.g. --set simulation.dt=1e-7 (repeatable)");
  run->add_flag("--quiet,-q", a.quiet, "no progress line");

  auto* check =
      app.add_subcommand("check", "validate a case file and print N, mass, Rayleigh step, dt and run-time estimates");
  check->add_option("CASE", a.case_path, "case file (TOML)")->required();
  check->add_option("--set", a.sets, "KEY=VALUE, as for run");
  check->add_option("--threads,-j", a.threads, "OpenMP threads for the speed estimate")->check(CLI::Range(1, 4096));
  auto* check_seed = check->add_option("--seed", seed, "random seed");

  auto* restart = app.add_subcommand("restart", "continue a run from a checkpoint (bitwise as if never stopped)");
  restart->add_option("CHECKPOINT", a.case_path, "checkpoint file, or a run folder (its newest checkpoint)")
      ->required();
  restart->add_option("--out,-o", a.out, "output folder (default: the run's own)");
  restart->add_option("--threads,-j", a.threads, "OpenMP threads")->check(CLI::Range(1, 4096));
  restart->add_option("--set", a.sets,
                      "KEY=VALUE: continue with a changed case from the first stage it changes (a raised target, "
                      "more load steps); repeatable");
  restart->add_flag("--quiet,-q", a.quiet, "no progress line");
  restart->add_flag("--accept-changed", a.accept_changed,
                    "continue although the case file or a file it reads changed since the run began");

  granum::calibrate::CalibrateArgs ca;
  auto* calibrate = app.add_subcommand(
      "calibrate", "fit case values to a measured curve: runs of the case as separate processes (docs/calibration.md)");
  calibrate->add_option("CAL", ca.file, "calibration file (TOML)")->required();
  calibrate->add_option("--out,-o", ca.out, "output folder (default: runs/<calibration file stem>)");
  calibrate->add_option("--workers,-w", ca.workers, "evaluations at once (default: the file's workers, else 1)")
      ->check(CLI::Range(1, 1024));
  calibrate->add_flag("--resume", ca.resume, "continue a stopped calibration in --out from its journal");
  calibrate->add_flag("--quiet,-q", ca.quiet, "no progress lines");
  calibrate->add_flag(
      "--check", ca.check,
      "validate the calibration file, the measured curves, the parameter keys and the case; run nothing");

  std::string keys_section;
  auto* keys = app.add_subcommand(
      "keys",
      "print the key tables of the case-file sections (docs/case-file.md; `keys calibration`: docs/calibration.md)");
  keys->add_option("SECTION", keys_section, "one section, e.g. oedometer (default: every table)");

  std::string plot_dir;
  auto* plot = app.add_subcommand("plot", "plot a run's series.csv with scripts/granum_plot.py (python3, matplotlib)");
  plot->add_option("RUN_DIR", plot_dir, "run folder")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return exit_input;
  }
  if (*seed_opt || *check_seed) a.seed = seed;
  if ((*run || *restart) && launched_ranks() > 1) {
#if defined(GRANUM_WITH_MPI)
    MPI_Init(&argc, &argv);
    int rc = exit_runtime;
    {
      granum::parallel::MpiComm comm;
      a.comm = &comm;
      rc = *run ? cmd_run(a) : cmd_restart(a);
    }
    MPI_Finalize();
    return rc;
#else
    std::fprintf(stderr,
                 "granum: started as one of %ld MPI ranks, but this granum was built without MPI (install "
                 "libopenmpi-dev and build again; docs/parallel.md). Start it without mpirun; use --threads for the "
                 "cores of one machine.\n",
                 launched_ranks());
    return exit_input;
#endif
  }
  if (*run) return cmd_run(a);
  if (*check) {
    // under mpirun every rank checks the same case: one report, and every rank's exit status
    if (launched_ranks() > 1 && launched_rank() != 0 &&
        (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr)))
      return exit_runtime;
    return cmd_check(a);
  }
  if (*restart) return cmd_restart(a);
  if (*plot) return cmd_plot(plot_dir);
  if (*calibrate) return granum::calibrate::cmd_calibrate(ca);
  if (*keys) return cmd_keys(keys_section, granum::calibrate::calibration_key_tables());
  return exit_input;
}
