#!/usr/bin/env python3
"""The oscillation in θ̇ and P_L while the valve is saturated (1–6 s), as docs/figures.md gives it.

    patchboard run PATCH --sample 0.001 --csv run.csv
    python3 docs/figures/oscillation.py run.csv [T0 T1]

Frequency: the peak, 2–10 Hz in steps of 0.01 Hz (above the slew's own slow bend), of the Fourier transform of θ̇ over the
window with its straight-line trend removed. Amplitude: peak-to-peak over the window of each
signal less its centred moving mean over exactly one period of that frequency (which removes the
slew's slow trend and nothing of the oscillation). Plain Python, no packages.
"""
import csv
import math
import sys


def load(path):
    rows = list(csv.DictReader(open(path)))
    t = [float(r["t"]) for r in rows]
    return t, {k: [float(r[k]) for r in rows] for k in rows[0] if k != "t"}


def frequency(t, y, t0, t1):
    idx = [i for i, x in enumerate(t) if t0 <= x <= t1]
    ts, ys = [t[i] for i in idx], [y[i] for i in idx]
    n = len(ts)
    tm, ym = sum(ts) / n, sum(ys) / n
    b = sum((a - tm) * (c - ym) for a, c in zip(ts, ys)) / sum((a - tm) ** 2 for a in ts)
    d = [c - ym - b * (a - tm) for a, c in zip(ts, ys)]

    def power(f):
        w = 2 * math.pi * f
        return abs(sum(v * complex(math.cos(w * a), -math.sin(w * a)) for a, v in zip(ts, d)))

    return max((2 + 0.01 * k for k in range(801)), key=power)


def peak_to_peak(t, y, f, t0, t1):
    dt = t[1] - t[0]
    w = int(round(1 / f / dt))
    h = w // 2
    pref = [0.0]
    for v in y:
        pref.append(pref[-1] + v)
    res = [y[i] - (pref[i - h + w] - pref[i - h]) / w
           for i, x in enumerate(t) if t0 <= x <= t1 and i - h >= 0 and i - h + w <= len(y)]
    return max(res) - min(res)


def main():
    path = sys.argv[1]
    t0, t1 = (float(sys.argv[2]), float(sys.argv[3])) if len(sys.argv) > 3 else (1.0, 6.0)
    t, c = load(path)
    f = frequency(t, c["theta_dot"], t0, t1)
    print(f"{path}: {f:.2f} Hz; θ̇ {peak_to_peak(t, c['theta_dot'], f, t0, t1):.3f} °/s p–p; "
          f"P_L {peak_to_peak(t, c['p_l'], f, t0, t1):.1f} psi p–p ({t0:g}–{t1:g} s)")


if __name__ == "__main__":
    main()
