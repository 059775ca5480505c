#!/usr/bin/env python3
"""Writes the synthetic ground-motion records of cases/sweeps/record-suite.toml, one in each
format sloshsph reads (docs/case-format.md, [excitation]). They are not recorded earthquakes:
band-limited sums of sinusoids with deterministic pseudo-random phases under a Jennings-type
envelope (quadratic rise, plateau, exponential decay), and one Gabor pulse. Run from this folder:

    python3 make_records.py

Standard library only; the output is the same on every run (a fixed linear congruential
generator, not Python's `random`)."""

import math

DT = 0.01       # s, 100 samples per second
DURATION = 8.0  # s


class Lcg:
    """Numerical Recipes' 32-bit LCG: deterministic and portable."""

    def __init__(self, seed):
        self.state = seed & 0xFFFFFFFF

    def uniform(self):
        self.state = (1664525 * self.state + 1013904223) & 0xFFFFFFFF
        return self.state / 2.0**32


def envelope(t, rise=1.0, plateau=3.0, decay=0.8):
    if t < rise:
        return (t / rise) ** 2
    if t < rise + plateau:
        return 1.0
    return math.exp(-decay * (t - rise - plateau))


def band_limited(seed, f_peak, width, n_waves=80, f_lo=0.2, f_hi=6.0):
    """Sum of n_waves sinusoids, frequencies evenly spaced in [f_lo, f_hi], amplitudes from a
    Gaussian bump around f_peak (Hz) of the given width, random phases; normalised to peak 1."""
    rng = Lcg(seed)
    waves = []
    for k in range(n_waves):
        f = f_lo + (f_hi - f_lo) * k / (n_waves - 1)
        amp = math.exp(-0.5 * ((f - f_peak) / width) ** 2)
        waves.append((f, amp, 2.0 * math.pi * rng.uniform()))
    n = int(round(DURATION / DT)) + 1
    a = []
    for i in range(n):
        t = i * DT
        s = sum(amp * math.sin(2.0 * math.pi * f * t + ph) for f, amp, ph in waves)
        a.append(envelope(t) * s)
    peak = max(abs(x) for x in a)
    return [x / peak for x in a]


def gabor(f_p=0.8, t0=3.0, sigma=1.2):
    n = int(round(DURATION / DT)) + 1
    return [math.cos(2.0 * math.pi * f_p * (i * DT - t0)) * math.exp(-(((i * DT - t0) / sigma) ** 2)) for i in range(n)]


def write_at2(path, a_g, title):
    with open(path, "w") as f:
        f.write("PEER NGA STRONG MOTION DATABASE RECORD\n")
        f.write(f"{title}\n")
        f.write("ACCELERATION TIME SERIES IN UNITS OF G\n")
        f.write(f"NPTS= {len(a_g):7d}, DT= {DT:.4f} SEC\n")
        for k in range(0, len(a_g), 5):
            f.write("".join(f"{x:15.7E}" for x in a_g[k:k + 5]) + "\n")


def write_knet(path, a_gal):
    # Counts of 7845 gal / 8223790 each (the strong-motion K-NET instruments' factor), offset
    # by a constant as real files are (the reader removes the mean).
    factor = 7845.0 / 8223790.0
    counts = [int(round(x / factor)) + 1000 for x in a_gal]
    header = [
        ("Origin Time", "2000/01/01 00:00:00"), ("Lat.", "0.000"), ("Long.", "0.000"),
        ("Depth. (km)", "10"), ("Mag.", "6.5"), ("Station Code", "SYN002"),
        ("Station Lat.", "0.0000"), ("Station Long.", "0.0000"), ("Station Height(m)", "0"),
        ("Record Time", "2000/01/01 00:00:05"), ("Sampling Freq(Hz)", "100Hz"),
        ("Duration Time(s)", f"{DURATION:g}"), ("Dir.", "N-S"),
        ("Scale Factor", "7845(gal)/8223790"), ("Max. Acc. (gal)", f"{max(abs(x) for x in a_gal):.3f}"),
        ("Last Correction", "2000/01/01 00:00:00"), ("Memo.", ""),
    ]
    with open(path, "w") as f:
        for k, v in header:
            f.write(f"{k:<18}{v}\n")
        for k in range(0, len(counts), 8):
            f.write("".join(f"{c:8d}" for c in counts[k:k + 8]) + "\n")


def write_csv(path, a, header, sep):
    with open(path, "w") as f:
        f.write(header + "\n")
        for i, x in enumerate(a):
            f.write(f"{i * DT:.2f}{sep}{x:.6e}\n")


if __name__ == "__main__":
    # Broad band around 1.5 Hz, in g.
    write_at2("synth-a.AT2", [0.1 * x for x in band_limited(11, 1.5, 1.0)], "Synthetic record A (sloshsph make_records.py), band-limited, 1.5 Hz")
    # Narrow band at 0.9 Hz, near the paper tank's first mode (0.846 Hz), in gal.
    write_knet("synth-b.NS", [100.0 * x for x in band_limited(23, 0.9, 0.25)])
    # Higher frequencies around 3 Hz, in m/s².
    write_csv("synth-c.csv", [1.0 * x for x in band_limited(37, 3.0, 1.0)], "time,acc", ",")
    # A Gabor pulse at 0.8 Hz, in g, semicolon-separated.
    write_csv("pulse-d.csv", [0.1 * x for x in gabor()], "time;acc_g", ";")
