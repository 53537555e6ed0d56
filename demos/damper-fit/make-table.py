#!/usr/bin/env python3
"""The synthetic damper test of demos/damper-fit: forces of the asymmetric digressive damper law
(doc/models.md section 5, the formula of src/model/vehicle_laws.c) at the true parameters, plus
Gaussian noise of standard deviation SIGMA from Python's random.gauss with a fixed seed. Prints the
velocities and forces lines of [target test]. Run once; its output is stored in damper-fit.ini."""
import math
import random

TRUE = dict(cr=13000.0, cj=5500.0, crh=6000.0, cjh=2500.0, vk=0.3)
SMOOTH = 0.02   # m/s, known (the law's rounding width)
SIGMA = 60.0    # N, the test rig's force scatter (standard deviation)
SEED = 2012


def ramp(x, w):
    if w <= 0:
        return max(x, 0.0)
    if x <= -w / 2:
        return 0.0
    if x >= w / 2:
        return x
    return (x + w / 2) ** 2 / (2 * w)


def force(v, cr, cj, crh, cjh, vk, w=SMOOTH):
    dr = cr * v + (crh - cr) * ramp(v - vk, w)
    dj = cj * v - (cjh - cj) * ramp(-v - vk, w)
    b = 0.5 * (1 + math.tanh(v / w))
    return b * dr + (1 - b) * dj


random.seed(SEED)
vel = [round(-0.8 + 0.1 * i, 10) for i in range(17)]
forces = [force(v, **TRUE) + SIGMA * random.gauss(0, 1) for v in vel]
print("velocities = " + ", ".join("%g" % v for v in vel))
print("forces = " + ", ".join("%.1f" % f for f in forces))
