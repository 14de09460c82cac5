"""The recording sets of tests/diagnosis/pendulum.rs, made by a model of the "real" pendulum
independent of patchboard (pend.py, plain-Python RK4 at 1 ms): four torque steps of 15 s at
100 Hz, three for estimation and one for validation, with Gaussian noise of 1° on θ and
0.04 rad/s on θ̇ (0.83 % and 1.6 % of the pens' full scales), and Coulomb friction at the pivot
of Fc (N·m; the patch has none), tanh-smoothed over 0.005 rad/s.

    python3 make_recordings.py coulomb 0.08 1
    python3 make_recordings.py none 0 2
"""
import os, random, sys, pend

out, Fc, seed = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
SD_TH, SD_W = 1.0, 0.04
runs = [("u3", 3.0, "estimation"), ("u5", 5.0, "estimation"), ("u6_5", 6.5, "estimation"), ("u4", 4.0, "validation")]
rng = random.Random(seed)
os.makedirs(out, exist_ok=True)
man = [f"# made by `python3 make_recordings.py {out} {Fc:g} {seed}`",
       "patch: ../../../../examples/textbook/pendulum-driven.yaml",
       "units: {theta: deg, theta_dot: rad/s}", "runs:"]
for name, us, role in runs:
    rec = pend.simulate(us, Fc=Fc, eps=0.005, t_end=15.0)
    with open(os.path.join(out, name + ".csv"), "w") as f:
        f.write("t,theta,theta_dot\n")
        for t, th, w in rec:
            f.write(f"{t:.3f},{th + rng.gauss(0, SD_TH):.5f},{w + rng.gauss(0, SD_W):.5f}\n")
    man += [f"  - name: {name}", f"    file: {name}.csv", f"    role: {role}",
            "    inputs:", f"      u: {{steps: [[0.5, {us}]]}}"]
open(os.path.join(out, "recordings.yaml"), "w").write("\n".join(man) + "\n")
