#!/usr/bin/env python3
"""Writes the synthetic long-period two-component ground motion of
cases/cylinder-long-period.toml: a PEER-style pair of .AT2 files (x: "NS", z: "EW"), 120 s at
100 samples/s, in g. Not a recorded earthquake. It imitates what long-period ground motion in a
sedimentary basin does to large tanks (the 2003 Tokachi-oki earthquake at Tomakomai): minutes of
shaking whose energy lies near the first sloshing period of a 40 m tank filled to 15 m, about
7 s (0.14 Hz), on top of a short, broad-band strong-motion part. Each component is the sum of

- a narrow band around 0.14 Hz (the convective period; a Gaussian bump of 0.02 Hz), under a
  slow envelope (15 s rise, 55 s of plateau, then a decay with a time constant of 20 s), and
- a broad band from 0.3 to 5 Hz around 1.5 Hz under a short envelope (2 s rise, 8 s of plateau,
  decay 0.5 /s), the body waves that drive the impulsive load;

with deterministic pseudo-random phases (the fixed generator of
cases/sweeps/records/make_records.py). The amplitudes put the linear first-mode wave height
at the wall at about 2 m (the tank's freeboard is 3 m): peak ground accelerations about 0.10 g
(NS) and 0.08 g (EW), of which the long-period bands are 0.013 g and 0.010 g. Standard library
only; the output is the same on every run. Run from this folder:

    python3 make_long_period_pair.py
"""

import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "sweeps", "records"))
import make_records as mr  # noqa: E402

DURATION = 120.0  # s
mr.DURATION = DURATION


def envelope(t, rise, plateau, decay_time):
    """Quadratic rise, plateau, exponential decay (time constant `decay_time`, s)."""
    if t < rise:
        return (t / rise) ** 2
    if t < rise + plateau:
        return 1.0
    return math.exp(-(t - rise - plateau) / decay_time)


def band(seed, f_peak, width, f_lo, f_hi, n_waves, env):
    """Sum of n_waves sinusoids with frequencies evenly spaced in [f_lo, f_hi] Hz, amplitudes
    from a Gaussian bump around f_peak of the given width, random phases, under `env`;
    normalised to a peak of 1."""
    rng = mr.Lcg(seed)
    waves = []
    for k in range(n_waves):
        f = f_lo + (f_hi - f_lo) * k / (n_waves - 1)
        waves.append((f, math.exp(-0.5 * ((f - f_peak) / width) ** 2), 2.0 * math.pi * rng.uniform()))
    n = int(round(DURATION / mr.DT)) + 1
    a = []
    for i in range(n):
        t = i * mr.DT
        a.append(env(t) * sum(amp * math.sin(2.0 * math.pi * f * t + ph) for f, amp, ph in waves))
    peak = max(abs(x) for x in a)
    return [x / peak for x in a]


def component(seed, long_g, broad_g):
    """One component, in g: the long-period band and the broad band, each scaled to its peak."""
    long_period = band(seed, 0.142, 0.02, 0.05, 0.4, 60, lambda t: envelope(t, 15.0, 55.0, 20.0))
    broad = band(seed + 1, 1.5, 1.0, 0.3, 5.0, 120, lambda t: envelope(t, 2.0, 8.0, 2.0))
    return [long_g * a + broad_g * b for a, b in zip(long_period, broad)]


if __name__ == "__main__":
    ns = component(301, 0.013, 0.10)
    ew = component(402, 0.010, 0.08)
    mr.write_at2("long-period-NS.AT2", ns, "Synthetic long-period pair (sloshsph make_long_period_pair.py), NS component")
    mr.write_at2("long-period-EW.AT2", ew, "Synthetic long-period pair (sloshsph make_long_period_pair.py), EW component")
