"""A friction sweep of a small oedometer from Python (README.md here; docs/python.md).

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/friction_sweep.py [OUT]

Runs small-oedometer.toml at five grain friction coefficients on two worker processes
(granum.sweep), reads each run folder (granum.read: run.json's oedometer summary), writes
OUT/friction_sweep.csv and the figure OUT/friction_sweep.png: the initial void ratio e0, the
secant stiffness E_oed of the last load step (10 -> 20 kPa) and K0 at 20 kPa against friction.
A second call resumes: finished runs are not redone.
"""

import sys
from pathlib import Path

import granum

HERE = Path(__file__).resolve().parent
FRICTION = [0.05, 0.1, 0.2, 0.4, 0.8]


def measure(run):
    oed = run.info["oedometer"]
    return {
        "e0": oed["e0"],
        "e_oed_last [Pa]": oed["load_steps"][-1]["e_oed"],
        "k0": oed["target"]["k0"],
        "strain_at_target": oed["target"]["strain"],
    }


def main(out):
    case = granum.Case.load(HERE / "small-oedometer.toml")
    df = granum.sweep(case, {"material.grain.friction": FRICTION}, workers=2, out=out / "runs", measure=measure)
    table = df[["material.grain.friction", "status", "e0", "e_oed_last [Pa]", "k0", "strain_at_target"]]
    table.to_csv(out / "friction_sweep.csv", index=False)
    print(table.to_string(index=False))

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    mu = table["material.grain.friction"]
    fig, ax = plt.subplots(1, 3, figsize=(11, 3.4), constrained_layout=True)
    ax[0].plot(mu, table["e0"], "o-")
    ax[0].set_ylabel("initial void ratio e0 [-]")
    ax[1].plot(mu, table["e_oed_last [Pa]"] / 1e6, "o-")
    ax[1].set_ylabel("E_oed, 10 -> 20 kPa [MPa]")
    ax[2].plot(mu, table["k0"], "o-", label="granum")
    ax[2].set_ylabel("K0 at 20 kPa [-]")
    for a in ax:
        a.set_xscale("log")
        a.set_xlabel("grain friction coefficient [-]")
        a.grid(alpha=0.3)
    fig.suptitle("small oedometer (64 grains): friction sweep with granum.sweep")
    fig.savefig(out / "friction_sweep.png", dpi=120)
    return table


if __name__ == "__main__":  # the guard forkserver workers need
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("runs/friction_sweep")
    out.mkdir(parents=True, exist_ok=True)
    main(out)
