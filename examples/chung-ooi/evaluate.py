#!/usr/bin/python3
"""Reads a Chung & Ooi run folder and prints delta_max, F_max and t_c next to Hertz theory.

Usage: /usr/bin/python3 evaluate.py RUN_DIR [RADIUS_m]
  delta_max = max(max_overlap [-]) * R                 (series.csv, every step)
  t_c       = time during which the grains touch: rows with contacts > 0 (sphere-sphere) or a
              non-zero wall force (sphere-plane), times dt
  F_max     = max |wall.plane.fz| (sphere-plane); for two spheres, from delta_max by Hertz,
              F = (4/3) E* sqrt(R*) delta^(3/2), since no wall measures it
"""
import csv
import json
import math
import os
import sys

run = sys.argv[1]
rows = list(csv.reader(open(os.path.join(run, "series.csv"))))
head, data = rows[0], [[float(x) for x in r] for r in rows[1:]]
col = {h: k for k, h in enumerate(head)}
case = json.load(open(os.path.join(run, "run.json")))["case"]
mat = case["material"][0]
R = float(sys.argv[2]) if len(sys.argv) > 2 else case["particles"][0]["radius"]
E, nu = mat["youngs_modulus"], mat["poisson_ratio"]
dt = data[1][0] - data[0][0]
ov = max(r[col["max_overlap [-]"]] for r in data)
delta = ov * R
if "wall.plane.fz [N]" in col:
    fz = [abs(r[col["wall.plane.fz [N]"]]) for r in data]
    f_max = max(fz)
    t_c = sum(1 for f in fz if f > 0) * dt
    E_eff, R_eff = E / (1 - nu * nu), R
else:
    E_eff, R_eff = E / (2 * (1 - nu * nu)), R / 2
    f_max = 4.0 / 3.0 * E_eff * math.sqrt(R_eff) * delta ** 1.5
    t_c = sum(1 for r in data if r[col["contacts [-]"]] > 0) * dt
print(f"delta_max = {delta * 1e6:.2f} um, F_max = {f_max / 1e3:.3f} kN, t_c = {t_c * 1e6:.2f} us  (dt = {dt:.3g} s)")
