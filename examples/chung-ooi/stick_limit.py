#!/usr/bin/python3
"""Stick limit of Chung & Ooi (2011) Test 6 for three tangential dashpots (one-dimensional model).

A sphere (Al alloy or nylon, R = 0.1 m) hits a rigid plane at v_n = 0.2 m/s with a contact-point
speed so small that it never slides (x -> infinity); Hertz normal force with the Tsuji-type
dashpot gamma sqrt(m* S_n) calibrated to e = 0.5, clipped at 0; Mindlin no-slip tangential
stiffness k_t = 8 G* a, total ("mindlin") or incremental with rescaling ("mindlin_rescale"), and
the tangential dashpot c_t = gamma sqrt(M k_t) with M = m* (granum, EDEM), M = 2/7 m* (the
contact point's tangential effective mass) or c_t = 0. The contact point moves by
dv_ct = -3.5 F_t / m dt (1/m + R^2/I = 3.5/m). Prints beta = -v_ct'/v_ct for each.
Usage: /usr/bin/python3 stick_limit.py
"""
import math


def impact(E, nu, rho, gamma, mass_factor, incremental, R=0.1, vn=0.2, steps=4000):
    m = rho * 4.0 / 3.0 * math.pi * R**3
    Es = E / (1 - nu * nu)
    Gs = E / (2 * (1 + nu)) / (2 - nu)
    d_max = (15 * m * vn**2 / (16 * Es * math.sqrt(R))) ** 0.4
    dt = 2.94 * d_max / vn / steps
    d, dd, u0 = 0.0, vn, 1e-6
    u, xi, T, a_prev, t = u0, 0.0, 0.0, 0.0, 0.0
    while True:
        a = math.sqrt(R * max(d, 0.0))
        fn = max(4.0 / 3.0 * Es * a * d + gamma * math.sqrt(m * 2 * Es * a) * dd, 0.0)
        kt = 8 * Gs * a
        ct = gamma * math.sqrt(mass_factor * m * kt)
        if incremental:
            if a < a_prev:
                T *= a / a_prev
            T += kt * u * dt
            ft = T + ct * u
        else:
            xi += u * dt
            ft = kt * xi + ct * u
        a_prev = a
        dd -= fn / m * dt
        u -= 3.5 * ft / m * dt
        d += dd * dt
        t += dt
        if d <= 0 and t > 10 * dt:
            return -u / u0, -dd / vn


def calibrate(E, nu, rho):
    lo, hi = 0.0, 3.0
    for _ in range(40):
        g = 0.5 * (lo + hi)
        if impact(E, nu, rho, g, 1.0, False, steps=1000)[1] > 0.5:
            lo = g
        else:
            hi = g
    return g


for name, E, nu, rho in [("al_alloy", 7.0e10, 0.33, 2700), ("nylon", 2.5e9, 0.4, 1000)]:
    g = calibrate(E, nu, rho)
    for label, mf in [("c_t on m*", 1.0), ("c_t on 2/7 m*", 2.0 / 7.0), ("no c_t", 0.0)]:
        b_tot = impact(E, nu, rho, g, mf, False)[0]
        b_inc = impact(E, nu, rho, g, mf, True)[0]
        print(f"{name:9s} {label:14s} beta: mindlin {b_tot:+.3f}  mindlin_rescale {b_inc:+.3f}")
