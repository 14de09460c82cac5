"""The Python binding against the CLI it shares its library code with.

The CLI is the workspace's `patchboard` binary: $PATCHBOARD_BIN when set, else built (or found
up to date) with `cargo build --locked -p patchboard`, honouring $CARGO_TARGET_DIR.
"""

from __future__ import annotations

import csv
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import patchboard

ROOT = Path(__file__).resolve().parents[2]
COURSE = ROOT / "examples" / "course-keeping"


@pytest.fixture(scope="session")
def cli():
    """The `patchboard` binary, as a function running it from the repository's root."""
    exe = os.environ.get("PATCHBOARD_BIN")
    if not exe:
        out = subprocess.run(
            ["cargo", "build", "--locked", "-p", "patchboard", "--message-format=json-render-diagnostics"],
            cwd=ROOT,
            check=True,
            stdout=subprocess.PIPE,
            text=True,
        ).stdout
        for line in out.splitlines():
            msg = json.loads(line)
            if msg.get("reason") == "compiler-artifact" and msg.get("executable") and msg["target"]["name"] == "patchboard":
                exe = msg["executable"]
        assert exe, "cargo built no patchboard binary"

    def call(*args, ok=True):
        r = subprocess.run([exe, *map(str, args)], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if ok:
            assert r.returncode == 0, r.stderr
        return r

    return call


def read_csv(path):
    """A CSV as written: the header, and every cell parsed as a float (shortest round-trip text
    reads back to the very number)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return header, {h: np.array([float(r[i]) for r in body]) for i, h in enumerate(header)}


RUNS = [
    ("examples/oscillator.yaml", [], {}, None),
    # A mod, a parameter and a command given as a dict (passed on as YAML, as --set takes it).
    (
        "patches/fig4-baseline.yaml",
        ["patches/mods/fig10-viscous-damping.yaml"],
        {"a33": 0.005, "theta0": {"steps": [[0.5, 10], [2, 0]]}},
        3.0,
    ),
]


@pytest.mark.parametrize("patch,mods,sets,t_end", RUNS)
@pytest.mark.parametrize("as_frame", [False, None])
def test_run_gives_the_numbers_of_the_cli_csv(cli, tmp_path, patch, mods, sets, t_end, as_frame):
    out = tmp_path / "run.csv"
    args = ["run", patch, "--csv", out]
    for m in mods:
        args += ["--mod", m]
    for k, v in sets.items():
        args += ["--set", f"{k}={json.dumps(v)}"]
    if t_end is not None:
        args += ["--t-end", t_end]
    cli(*args)
    header, expected = read_csv(out)

    r = patchboard.run(ROOT / patch, mods=[ROOT / m for m in mods], set=sets, t_end=t_end, as_frame=as_frame)
    assert list(r.keys()) == header  # `t`, then the pens in order (a dict's keys, a frame's columns)
    for h in header:
        got = np.asarray(r[h], dtype=float)
        assert got.shape == expected[h].shape, h
        assert np.array_equal(got, expected[h]), f"{h}: {np.abs(got - expected[h]).max()}"
    assert r.attrs["units"]["t"] == "s"
    assert r.attrs["overloads"] == [] and r.attrs["diverged"] is None
    if patch.endswith("fig4-baseline.yaml"):
        assert r.attrs["units"]["theta"] == "deg" and r.attrs["units"]["p_l"] == "psi"
        assert "fig10-viscous-damping" in r.attrs["title"]
    if as_frame is None:
        pd = pytest.importorskip("pandas")
        assert isinstance(r, pd.DataFrame)
    else:
        assert isinstance(r, patchboard.Recording) and isinstance(r["t"], np.ndarray)


def test_overloads_are_reported_as_the_cli_prints_them(cli):
    patch, mod = ROOT / "patches/fig4-as-communicated.yaml", ROOT / "patches/mods/eq7-as-written.yaml"
    r = patchboard.run(patch, mods=mod, halt_on_overload=True, as_frame=False)
    assert r.attrs["halted"] and r.attrs["overloads"]
    printed = cli("run", patch, "--mod", mod, "--halt-on-overload", ok=False)
    assert printed.returncode == 3
    for o in r.attrs["overloads"]:
        assert o["text"] in printed.stdout


PROGRESS = []


@pytest.fixture(scope="session")
def course():
    """The course-keeping recordings diagnosed once (a few seconds), the patch from the manifest."""
    return patchboard.diagnose(data=COURSE / "recordings", progress=lambda done, total, what: PROGRESS.append(what))


def test_diagnose_names_the_rate_limit_in_the_course_keeping_recordings(course, tmp_path):
    d, calls = course, PROGRESS
    assert d.verdict == "discrepancy", d.summary
    assert d.causes[0] == "rudder_rate_limit", d.summary
    assert "rudder_rate_limit" in d.summary and d.report["causes"][0]["id"] == "rudder_rate_limit"
    assert d.patch.resolve() == COURSE / "ideal.yaml"
    assert calls, "progress was reported"
    # The extended patch adds the limit's hypothesis and runs.
    assert "rudder_rate_limit.yaml" in d.extended
    extended = d.save(tmp_path / "diagnosis")
    for f in ["report.json", "report.md", "extended.yaml", "run-turn5.png", "ranking.png"]:
        assert (tmp_path / "diagnosis" / f).is_file(), f
    assert json.loads((tmp_path / "diagnosis" / "report.json").read_text())["verdict"] == "discrepancy"
    r = patchboard.run(extended, t_end=5, as_frame=False)
    assert "extended" in r.attrs["title"] and r.attrs["diverged"] is None
    # The residuals: what the extended patch leaves is smaller than what the patch leaves.
    p = d.predictions(as_frame=False)
    assert set(p) == {"turn5", "gust", "turn-4_sharp"}
    turn = p["turn5"]
    assert turn.attrs["units"]["psi"] == "deg"
    rms = lambda x: float(np.sqrt(np.mean(np.square(x))))  # noqa: E731
    assert rms(turn["delta"] - turn["delta_extended"]) < rms(turn["delta"] - turn["delta_patch"])


def test_diagnose_writes_the_report_the_cli_writes(course, cli, tmp_path):
    printed = cli("diagnose", "--data", COURSE / "recordings", "--out", tmp_path / "cli")
    # The CLI prints the verdict a sentence to a line, the first after "verdict: ".
    lines = printed.stdout.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("verdict: "))
    sentences = [lines[start][len("verdict: ") :]]
    for line in lines[start + 1 :]:
        if not line.startswith("  "):
            break
        sentences.append(line[2:])
    assert " ".join(sentences) == course.summary, printed.stdout
    course.save(tmp_path / "py")
    names = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert names == sorted(p.name for p in (tmp_path / "py").iterdir())
    for n in names:  # report.json, report.md, extended.yaml and the charts, to the byte
        assert (tmp_path / "py" / n).read_bytes() == (tmp_path / "cli" / n).read_bytes(), n


BAD = """\
patch: bad
components:
  x: {kind: integrator, inputs: [x], ic: -1}
  y: {kind: flux_capacitor, input: x}
pens:
  - {id: x, signal: x}
"""


def test_run_gives_the_sensitivities_the_cli_writes(cli, tmp_path):
    patch = ROOT / "patches/fig4-baseline.yaml"
    out = tmp_path / "sensitivities.csv"
    cli("run", patch, "--t-end", 3, "--set", "speed_ratio=0.8", "--sensitivity", "pot4",
        "--sensitivity", "speed_ratio", "--sensitivity-csv", out)
    header, expected = read_csv(out)
    r = patchboard.run(patch, set={"speed_ratio": 0.8}, t_end=3, sensitivity=["pot4", "speed_ratio"], as_frame=False)
    assert [k for k in r.keys() if k.startswith("d(")] == header[1:]
    for h in header[1:]:
        assert np.array_equal(np.asarray(r[h], dtype=float), expected[h]), h
    assert r.attrs["units"]["d(theta)/d(pot4)"] == "deg per unit of pot4"
    assert np.abs(expected["d(theta)/d(pot4)"]).max() > 0
    with pytest.raises(patchboard.PatchError, match="keeps a value"):
        patchboard.run(ROOT / "examples/textbook/triangle.yaml", sensitivity="rate")


def test_a_bad_patch_raises_with_the_file_and_line(cli, tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(BAD)
    with pytest.raises(patchboard.PatchError) as e:
        patchboard.run(path)
    assert isinstance(e.value, ValueError)
    message = str(e.value)
    assert f"{path}:4:" in message, message
    first = e.value.diagnostics[0]
    assert (first["file"], first["line"], first["component"]) == (str(path), 4, "y"), first
    assert "flux_capacitor" in first["message"]
    # The very text the CLI prints, exit code 2.
    printed = cli("run", path, ok=False)
    assert printed.returncode == 2
    assert printed.stderr.strip() == message.strip()


def test_bad_settings_raise_patch_errors_as_the_cli_words_them():
    with pytest.raises(patchboard.PatchError, match="did you mean `speed_ratio`"):
        patchboard.run(ROOT / "patches/fig4-baseline.yaml", set={"spead_ratio": 0.5})
    with pytest.raises(patchboard.PatchError, match=r"dt must be in \(0, t_end\]"):
        patchboard.run(ROOT / "patches/fig4-baseline.yaml", dt=-1)
    with pytest.raises(patchboard.PatchError) as e:
        patchboard.diagnose(data=ROOT / "no-such-set")
    assert e.value.diagnostics and e.value.diagnostics[0]["file"].endswith("recordings.yaml")


def test_pots_gives_the_rows_of_pots_json(cli):
    patch = ROOT / "patches/fig4-baseline.yaml"
    printed = cli("pots", patch, "--json", ok=False)
    assert printed.returncode in (0, 1), printed.stderr
    assert patchboard.pots(patch, as_frame=False) == json.loads(printed.stdout)
    rows = patchboard.pots(ROOT / "patches/fig4-as-communicated.yaml", as_frame=False)
    off = {r["pot"] for r in rows if r["difference"] is not None}
    assert off == {"pot10", "pot11"}, off  # the two settings mis-communicated (README)


def test_synth_writes_the_set_the_cli_writes(cli, tmp_path):
    patch, runs = ROOT / "examples/course-keeping/ideal.yaml", ROOT / "examples/course-keeping/runs.yaml"
    mod, setting = COURSE / "hypotheses/rudder_rate_limit.yaml", "rl_omega=8"
    cli("synth", "--patch", patch, "--mod", mod, "--set", setting, "--runs", runs, "--noise", 0.005,
        "--coloured-noise", 0.01, "--noise-time", 2, "--rate", 20, "--seed", 7, "--out", tmp_path / "cli")
    got = patchboard.synth(patch, runs, tmp_path / "py", mods=mod, set=[setting], noise=0.005,
                           coloured_noise=0.01, noise_time=2, rate=20, seed=7, as_frame=False)
    names = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert names == sorted(p.name for p in (tmp_path / "py").iterdir())
    for n in names:
        assert (tmp_path / "py" / n).read_bytes() == (tmp_path / "cli" / n).read_bytes(), n
    header, expected = read_csv(tmp_path / "cli" / "turn5.csv")
    assert list(got["turn5"].keys()) == header
    for h in header:
        assert np.array_equal(got["turn5"][h], expected[h]), h
    assert got["turn5"].attrs["units"]["psi"] == "deg"


def test_a_discrepancy_in_the_measurement_alone_is_said_so():
    # The quarter car's rig with nothing hidden but its accelerometer's 10 ms lag; no catalogue
    # beside the patch, so the built-in lags and the pots are the hypotheses.
    d = patchboard.diagnose(data=ROOT / "tests" / "data" / "quarter-car" / "none")
    assert d.verdict == "discrepancy" and d.causes == ["lag_a_s"], d.summary
    assert d.measurement_only and d.partial is None, d.summary
    assert d.summary.startswith("Discrepancy in the measurement, not the patch"), d.summary


def test_kinds_lists_the_engine_registry():
    names = [k for k, _ in patchboard.kinds()]
    assert "integrator" in names and "pot" in names
