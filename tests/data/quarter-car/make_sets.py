"""Recording sets of the "real" quarter car (qcar.py, plain-Python RK4 at 0.1 ms), with a rig's mess:
per-run offsets on every channel, a 10 ms first-order lag on the accelerometer (a_s), white noise,
12-bit quantisation over ±full scale, 500 Hz; four 4 s runs, `updown` for validation.
    python3 make_sets.py cubic cubic 11
    python3 make_sets.py bump bump 12
    python3 make_sets.py none none 13
"""
import math, os, random, sys, qcar

out, kind, seed = sys.argv[1], sys.argv[2], int(sys.argv[3])
HIDDEN = {'cubic': dict(k3=5e6), 'bump': dict(kb=80000.0, dlim=0.03), 'none': {}}[kind]
FS = {'a_s': 15.0, 'z_s': 0.1, 'travel': 0.1}
COL = {'a_s': 6, 'z_s': 1, 'travel': 5}
NOISE = 0.003          # white noise, fraction of full scale
OFFSET_SD = {'a_s': 0.10, 'z_s': 0.002, 'travel': 0.0015}
LAG = {'a_s': 0.010}
BITS, RATE, DUR, FINE = 12, 500, 4.0, 1e-4
runs = [('step5', [(0.5, 0), (0.55, 0.05)], 'estimation'),
        ('bump4', [(0.5, 0), (0.55, 0.04), (0.65, 0.04), (0.7, 0)], 'estimation'),
        ('down4', [(0.5, 0), (0.54, -0.04)], 'estimation'),
        ('updown', [(0.5, 0), (0.54, 0.045), (2.0, 0.045), (2.04, 0)], 'validation')]
rng = random.Random(seed)
os.makedirs(out, exist_ok=True)
man = [f"# made by `python3 make_sets.py {out} {kind} {seed}` (hidden: {HIDDEN or 'nothing'})",
       "patch: ../../../../examples/textbook/quarter-car.yaml", "units: {a_s: m/s^2, z_s: m, travel: m}", "runs:"]
step = int(round(1 / RATE / FINE))
truth = {}
for name, pts, role in runs:
    o = qcar.simulate(pts, DUR, dt=FINE, sample=FINE, **HIDDEN)
    sig = {k: [r[c] for r in o] for k, c in COL.items()}
    truth[name] = {k: (min(v), max(v)) for k, v in sig.items()}
    for k, tau in LAG.items():          # exact first-order lag, input linear between fine samples
        a = math.exp(-FINE / tau); y = sig[k][0]; f = [y]
        for x0, x1 in zip(sig[k], sig[k][1:]):
            y = a * y + (1 - a) * x0 + (x1 - x0) * (1 - (tau / FINE) * (1 - a))   # exact for x linear between samples
            f.append(y)
        sig[k] = f
    off = {k: rng.gauss(0, sd) for k, sd in OFFSET_SD.items()}
    with open(os.path.join(out, name + '.csv'), 'w') as fh:
        fh.write('t,' + ','.join(FS) + '\n')
        for i in range(0, len(o), step):
            vals = []
            for k, fs in FS.items():
                v = sig[k][i] + off[k] + rng.gauss(0, NOISE * fs)
                q = 2 * fs / 2 ** BITS
                vals.append(f"{q * round(v / q):.6g}")
            fh.write(f"{o[i][0]:.4f}," + ','.join(vals) + '\n')
    road = '{ramp: [' + ', '.join(f'[{t}, {v}]' for t, v in pts) + ']}'
    man += [f"  - name: {name}", f"    file: {name}.csv", f"    role: {role}", "    inputs:", f"      road: {road}"]
    print(name, {k: f"{v:+.4f}" for k, v in off.items()}, 'travel range', f"{truth[name]['travel'][0]:.4f}..{truth[name]['travel'][1]:.4f}")
open(os.path.join(out, 'recordings.yaml'), 'w').write('\n'.join(man) + '\n')
