#!/usr/bin/python3
"""Solid fraction of the settled bed of the pour-box example, away from walls and free surface.

Usage: /usr/bin/python3 solid_fraction.py RUN_DIR
Samples points in a core region (8 mm from the side walls, from 4 mm above the floor to 6 mm
below the bed surface) and counts those inside a grain of RUN_DIR/particles_final.csv.
"""
import csv
import os
import random
import sys

rows = list(csv.DictReader(open(os.path.join(sys.argv[1], "particles_final.csv"))))
grains = [(float(r["x"]), float(r["y"]), float(r["z"]), float(r["radius"])) for r in rows]
tops = sorted(z + r for _, _, z, r in grains)
surface = sum(tops[-len(tops) // 20:]) / (len(tops) // 20)  # mean height of the top 5 % of grains
random.seed(1)
n, hit = 20000, 0
for _ in range(n):
    p = (random.uniform(0.008, 0.032), random.uniform(0.008, 0.032), random.uniform(0.004, surface - 0.006))
    hit += any((p[0] - x) ** 2 + (p[1] - y) ** 2 + (p[2] - z) ** 2 < r * r for x, y, z, r in grains)
print(f"{len(grains)} grains, bed surface at {surface * 1e3:.1f} mm, core solid fraction {hit / n:.3f} (+/- {1.0 / n ** 0.5:.3f})")
