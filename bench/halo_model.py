#!/usr/bin/env python3
"""Halo traffic per step and rank, and the weak-scaling efficiency it predicts (docs/scaling.md).

A rank owns n = N / P grains in a slab (as built: parallel/slabs.hpp) or in a block of a recursive
coordinate bisection (the next step). Its ghosts are the grains within the halo width w of its
region: for a slab of thickness t across the whole section, 2 w / t of its own; for a cube of side
b, (1 + 2 w / b)^3 - 1. Each step a ghost's motion (x, v, omega, q: 104 bytes) comes from its
owner, and every rank joins a few exact reductions. The time of a step is

    T = c n (1 + f) + messages * alpha + bytes / beta + reductions * alpha * log2(P)

with c the compute time per grain-step (measured on one core), f the share of a rank's rows whose
first grain is a ghost (evaluated on both sides, Newton off: about half the ghosts' rows), alpha
the network latency and beta its bandwidth. The efficiency is c n / T.

Usage: bench/halo_model.py [c_ns]   (default 45 ns: the lattice case on one core of the project's
machine, bench/scaling)
"""
import math
import sys

c = (float(sys.argv[1]) if len(sys.argv) > 1 else 45.0) * 1e-9  # s per grain-step
d = 1.0  # grain diameter (lengths in d)
phi = 0.6  # solid fraction
w = 1.2 * d  # halo width: 2 R_max + skin, a polydisperse sand with skin 0.2 R_min
ghost_bytes = 104  # x, v, omega (3 doubles each) and q (4 doubles)
alpha = 2e-6  # s, an InfiniBand message
beta = 10e9  # bytes/s a rank
reductions = 4  # per step: the rebuild decision, the wall totals, the blow-up check, (a rebuild's cut)


def region(N, P, kind, aspect=1.0):
    """Ghosts and neighbour messages of one rank: a box of N grains, height = aspect * side."""
    n = N / P
    volume = N * math.pi / 6 * d**3 / phi
    side = (volume / aspect) ** (1 / 3)  # the section's side; the height is aspect * side
    if kind == "slabs":
        t = aspect * side / P  # slabs along the longest axis (the height)
        ghosts = n * 2 * w / t
        neighbours = 2 * math.ceil(w / t)  # slabs thinner than w: ghosts from several ranks away
    else:
        b = (volume / P) ** (1 / 3)
        ghosts = n * ((1 + 2 * w / b) ** 3 - 1)
        neighbours = 26
    return n, ghosts, neighbours


def step(N, P, kind, aspect=1.0):
    n, g, m = region(N, P, kind, aspect)
    f = 0.5 * g / n
    t_compute = c * n * (1 + f)
    t_comm = m * alpha + g * ghost_bytes / beta + reductions * alpha * max(1, math.log2(P))
    return n, g, m, g * ghost_bytes, c * n / (t_compute + t_comm)


print(f"c = {c*1e9:.0f} ns a grain-step, w = {w:.1f} d, phi = {phi}, {ghost_bytes} bytes a ghost, "
      f"alpha = {alpha*1e6:.0f} us, beta = {beta/1e9:.0f} GB/s")
print("N      P     decomposition       grains/rank  ghosts/rank  messages  bytes/step/rank  efficiency")
for N, P in [(1e4, 2), (1e6, 16), (1e8, 1000)]:
    for kind, aspect, name in [("slabs", 1, "slabs, cube"), ("slabs", 4, "slabs, tall cell 4:1"),
                               ("blocks", 1, "blocks (RCB), cube")]:
        n, g, m, by, eff = step(N, P, kind, aspect)
        print(f"{N:<6.0e} {P:<5d} {name:<20} {n:>10.3g}  {g:>11.3g}  {m:>8d}  {by:>15.3g}  {eff:>9.0%}")
