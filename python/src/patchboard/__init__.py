"""patchboard from Python: run a patch, check its pots, diagnose recordings, make recordings.

Every function calls the library code the ``patchboard`` command line calls (the native module
``patchboard._patchboard`` is built from the workspace's crates); nothing is computed twice.

Arguments mirror the CLI's options: ``mods`` is ``--mod`` (a path or a list of paths, applied in
order), ``set`` is ``--set`` (a mapping ``{name: value}``, or ``"NAME=VALUE"`` strings; a
value is a number, a command such as ``{"steps": [[0.5, 10], [8, 0]]}``, or YAML text as
``--set`` takes it), ``pots`` is ``--pots`` (``"settings"`` or ``"computed"``).

Tables (``run``, ``pots``, ``synth``, ``Diagnosis.predictions``) follow one rule: a pandas
``DataFrame`` when pandas can be imported, else plain Python (a dict of numpy arrays, or a list
of dicts); ``as_frame=True`` insists on pandas and ``as_frame=False`` never uses it. Either
way the table's ``attrs`` dict holds the units (``attrs["units"]``, ``"t"`` in ``s``) and what
the CLI's summary prints.

Errors: a bad patch, mod, setting or recording set raises :class:`PatchError` (a
``ValueError``) whose message is the located diagnostics the CLI prints, and whose
``diagnostics`` lists them (file, line, column, component, message, help; a line of 0 is the
file as a whole, one that cannot be read); a run or diagnosis
that fails raises :class:`RunError`.
"""

from __future__ import annotations

import json
import numbers
import os
from pathlib import Path
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _patchboard as _native
from ._errors import PatchboardError, PatchError, RunError

__all__ = [
    "run",
    "pots",
    "diagnose",
    "synth",
    "kinds",
    "Diagnosis",
    "Recording",
    "PatchboardError",
    "PatchError",
    "RunError",
]
__version__ = _native.__version__

PathLike = Union[str, "os.PathLike[str]"]
Settings = Union[None, Mapping[str, Any], Iterable[Union[str, Tuple[str, Any]]]]


class Recording(dict):
    """Columns by name (``"t"`` first, then each pen) as numpy arrays, with ``attrs``: what a
    pandas DataFrame would carry (``units``, ``labels``, ``full_scale``, the run's summary)."""

    def __init__(self, columns: Mapping[str, np.ndarray], attrs: Dict[str, Any]):
        super().__init__(columns)
        self.attrs = attrs

    @property
    def units(self) -> Dict[str, str]:
        return self.attrs.get("units", {})


def _pandas(as_frame: Optional[bool]):
    """pandas, when the table is to be a DataFrame."""
    if as_frame is False:
        return None
    try:
        import pandas
    except ImportError:
        if as_frame:
            raise
        return None
    return pandas


def _table(columns: Dict[str, np.ndarray], attrs: Dict[str, Any], as_frame: Optional[bool]):
    pd = _pandas(as_frame)
    if pd is None:
        return Recording(columns, attrs)
    frame = pd.DataFrame(columns)
    frame.attrs.update(attrs)
    return frame


def _path(p: PathLike) -> str:
    return os.fspath(p)


def _mods(mods: Union[None, PathLike, Sequence[PathLike]]) -> List[str]:
    if mods is None:
        return []
    if isinstance(mods, (str, os.PathLike)):
        return [_path(mods)]
    return [_path(m) for m in mods]


def _value_text(name: str, v: Any) -> str:
    """A ``set=`` value as ``--set`` takes it: a number in its shortest exact form, a command
    (dict or list) as JSON (which is YAML), text as written."""
    if isinstance(v, bool):
        raise TypeError(f"set {name}={v!r}: give a number, a command or YAML text, not a bool")
    if isinstance(v, numbers.Integral):
        return str(int(v))
    if isinstance(v, numbers.Real):
        return repr(float(v))
    if isinstance(v, str):
        return v
    if isinstance(v, (Mapping, list, tuple)):
        return json.dumps(_plain(v))
    raise TypeError(f"set {name}={v!r}: give a number, a command such as {{'steps': [[0.5, 10]]}} or YAML text")


def _plain(v: Any) -> Any:
    """numpy numbers and tuples as JSON takes them."""
    if isinstance(v, Mapping):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple, np.ndarray)):
        return [_plain(x) for x in v]
    if isinstance(v, numbers.Integral) and not isinstance(v, bool):
        return int(v)
    if isinstance(v, numbers.Real) and not isinstance(v, bool):
        return float(v)
    return v


def _sets(set: Settings) -> List[Tuple[str, str]]:
    if set is None:
        return []
    if isinstance(set, Mapping):
        return [(str(k), _value_text(str(k), v)) for k, v in set.items()]
    if isinstance(set, str):
        set = [set]
    out = []
    for item in set:
        if isinstance(item, str):
            name, eq, value = item.partition("=")
            if not eq:
                raise PatchError(
                    f"error: --set {item}: `--set {item}` must read NAME=VALUE",
                    [{"file": None, "line": None, "column": None, "component": None,
                      "message": f"--set {item}: `--set {item}` must read NAME=VALUE", "help": None}],
                )
            out.append((name, value))
        else:
            name, value = item
            out.append((str(name), _value_text(str(name), value)))
    return out


def kinds() -> List[Tuple[str, str]]:
    """The component kinds the engine knows, as ``patchboard kinds`` lists them: (name, summary)."""
    return list(_native.kinds())


def run(
    patch: PathLike,
    mods: Union[None, PathLike, Sequence[PathLike]] = None,
    set: Settings = None,
    t_end: Optional[float] = None,
    *,
    dt: Optional[float] = None,
    sample: Optional[float] = None,
    method: Optional[str] = None,
    pots: str = "settings",
    halt_on_overload: bool = False,
    sensitivity: Union[None, str, Sequence[str]] = None,
    as_frame: Optional[bool] = None,
):
    """Runs a patch as ``patchboard run`` does and gives the recorder's samples.

    Columns ``t`` (s) and one per pen (by id, in the pen's physical unit): the numbers the CLI
    writes with ``--csv``. ``attrs`` holds ``units``, ``labels`` and ``full_scale`` per column,
    and the run's summary: ``title``, ``overloads`` (a list of dicts, each with the CLI's
    ``text``), ``diverged`` (``None`` or ``{t, component, value}``), ``halted``, ``steps``,
    ``simulated``, ``mode_changes``, ``method``, ``dt``, ``sample``, ``t_end``.

    ``t_end``, ``dt``, ``sample``, ``method`` (``"rk4"`` or ``"dopri"``) override the patch's
    ``run:`` defaults, as the CLI's options do. A run that diverges comes back with what it
    recorded, and ``attrs["diverged"]`` says where.

    ``sensitivity`` names run inputs, parameters or pot dials (``--sensitivity``): for each,
    columns ``d(PEN)/d(NAME)`` of how every pen moves with it, stepped beside the run (the
    numbers the CLI writes with ``--sensitivity-csv``; units ``PEN's unit per unit of NAME``).
    A name that is no number, or a patch the tangents do not follow, raises ``PatchError``; a
    name along which the run has no derivative, ``RunError``.
    """
    names = [sensitivity] if isinstance(sensitivity, str) else list(sensitivity or [])
    r = _native.run(
        _path(patch),
        _mods(mods),
        _sets(set),
        t_end=None if t_end is None else float(t_end),
        dt=None if dt is None else float(dt),
        sample=None if sample is None else float(sample),
        method=method,
        pots=pots,
        halt_on_overload=bool(halt_on_overload),
        sensitivity=[str(n) for n in names],
    )
    columns: Dict[str, np.ndarray] = {"t": r["t"]}
    units = {"t": "s"}
    labels = {"t": "t"}
    full_scale: Dict[str, float] = {}
    for p in r["pens"]:
        columns[p["id"]] = p["values"]
        units[p["id"]] = p["unit"]
        labels[p["id"]] = p["label"]
        full_scale[p["id"]] = p["full_scale"]
    for d in r["sensitivities"]:
        column = f"d({d['pen']})/d({d['name']})"
        columns[column] = d["values"]
        units[column] = f"{d['unit']} per unit of {d['name']}"
        labels[column] = column
    attrs = {k: v for k, v in r.items() if k not in ("t", "pens", "sensitivities")}
    attrs.update(units=units, labels=labels, full_scale=full_scale)
    return _table(columns, attrs, as_frame)


def pots(
    patch: PathLike,
    mods: Union[None, PathLike, Sequence[PathLike]] = None,
    set: Settings = None,
    *,
    table: Optional[PathLike] = None,
    pots: str = "settings",
    as_frame: Optional[bool] = None,
):
    """Every pot against its expression and the published table, as ``patchboard pots --json``:
    one row per pot (``pot``, ``expression``, ``computed``, ``setting``, ``published``,
    ``source``, ``difference``, ``status``, ``reason``…). The published table is ``table`` or
    ``table2.yaml`` beside the patch, when there is one."""
    rows = json.loads(
        _native.pots(_path(patch), _mods(mods), _sets(set), table=None if table is None else _path(table), pots=pots)
    )
    pd = _pandas(as_frame)
    if pd is None:
        return rows
    return pd.DataFrame(rows)


class Diagnosis:
    """A diagnosis of a recording set, as ``patchboard diagnose`` reports it.

    ``verdict`` (``"discrepancy"``, ``"ambiguous"``, ``"consistent"`` or ``"not explained"``),
    ``summary`` (the verdict paragraph, which the CLI prints a sentence to a line), ``partial`` and
    ``measurement_only`` (what qualifies it), ``report`` (``report.json`` as a dict:
    ``causes``, ``minor``, ``ranking``, ``noise``, ``nuisances``…), ``causes`` (the ids of the
    effects found), ``symptoms`` (of the patch as it is) and ``symptoms_left`` (of what the
    extended patch leaves), ``markdown`` (``report.md``), ``extended`` (``extended.yaml``, the
    patch extended with what was found; its paths are relative to ``out`` when one was given,
    else to the current directory: write it with :meth:`save`), ``extended_settings``
    (``extended-settings.yaml`` or ``None``), :meth:`predictions` and :meth:`charts`.
    """

    def __init__(self, native: Any, out: Optional[PathLike] = None):
        self._native = native
        self.report: Dict[str, Any] = json.loads(native.report_json())
        self.verdict: str = native.verdict()
        self.summary: str = native.verdict_text()
        self.symptoms: List[str] = list(native.symptoms())
        #: What the extended patch still leaves, in the same words.
        self.symptoms_left: List[str] = list(native.symptoms_left())
        self.markdown: str = native.markdown()
        self.elapsed: float = native.elapsed()
        self.data = Path(native.data())
        self.patch = Path(native.patch())
        self.extended, self.extended_settings = native.extended(_path(out) if out is not None else os.curdir)
        self._predictions: Optional[Dict[str, Any]] = None

    @property
    def partial(self) -> Optional[str]:
        """Why the extended patch explains the recordings only in part (a structure remains), or
        ``None``: the verdict's findings then stand in for a cause it may lack."""
        return self.report.get("partial")

    @property
    def measurement_only(self) -> bool:
        """Whether every cause is the recording's (a lag on its channels), the patch itself right."""
        return bool(self.report.get("measurement_only"))

    @property
    def causes(self) -> List[str]:
        """The ids of the effects found, largest first (``rudder_rate_limit``, ``pot_a10``…)."""
        return [c["id"] for c in self.report.get("causes", [])]

    def extended_patch(self, out: PathLike) -> Tuple[str, Optional[str]]:
        """``extended.yaml`` and ``extended-settings.yaml`` to stand in directory ``out``."""
        return self._native.extended(_path(out))

    def charts(self) -> Dict[str, bytes]:
        """The CLI's charts as PNG bytes by file name (``run-NAME.png``, ``ranking.png``…)."""
        return dict(self._native.charts())

    def predictions(self, as_frame: Optional[bool] = None) -> Dict[str, Any]:
        """Every run, by name, as recorded and as simulated at the recorded instants: columns
        ``t``, then per channel ``PEN`` (recorded), ``PEN_patch`` (the patch as it is) and
        ``PEN_extended`` (the extended patch), each simulation shifted by the offsets the
        diagnosis read, as the charts draw them. ``attrs`` holds ``units`` and ``full_scale``."""
        if self._predictions is None:
            self._predictions = self._native.predictions()
        out = {}
        for name, r in self._predictions.items():
            columns: Dict[str, np.ndarray] = {"t": r["t"]}
            units = {"t": "s"}
            full_scale = {}
            for c, ch in r["channels"].items():
                columns[c] = ch["recorded"]
                columns[f"{c}_patch"] = ch["patch"]
                columns[f"{c}_extended"] = ch["extended"]
                for k in (c, f"{c}_patch", f"{c}_extended"):
                    units[k] = ch["unit"]
                    full_scale[k] = ch["full_scale"]
            out[name] = _table(columns, {"run": name, "units": units, "full_scale": full_scale}, as_frame)
        return out

    def save(self, out: PathLike) -> Path:
        """Writes what ``patchboard diagnose --out OUT`` writes (``report.json``, ``report.md``,
        ``extended.yaml``, ``extended-settings.yaml`` when needed, the charts) into ``out``,
        made as needed, and gives the path of ``extended.yaml``."""
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        extended, settings = self._native.extended(os.fspath(out))
        files: List[Tuple[str, bytes]] = [
            ("report.json", (self._native.report_json() + "\n").encode()),
            ("report.md", self.markdown.encode()),
            ("extended.yaml", extended.encode()),
        ]
        if settings is not None:
            files.append(("extended-settings.yaml", settings.encode()))
        files.extend(self._native.charts())
        for name, data in files:
            (out / name).write_bytes(data)
        return out / "extended.yaml"

    def __repr__(self) -> str:
        return f"<patchboard.Diagnosis {self.verdict}: {', '.join(self.causes) or 'no cause'}>"

    def __str__(self) -> str:
        return self.summary


def diagnose(
    patch: Optional[PathLike] = None,
    data: Optional[PathLike] = None,
    *,
    mods: Union[None, PathLike, Sequence[PathLike]] = None,
    set: Settings = None,
    out: Optional[PathLike] = None,
    catalogue: Optional[PathLike] = None,
    offsets: str = "auto",
    drift: str = "auto",
    pots: str = "settings",
    pots_fitted: int = 3,
    validate: Sequence[str] = (),
    progress: Optional[Callable[[int, int, str], None]] = None,
) -> Diagnosis:
    """Diagnoses a recording set against a patch, as ``patchboard diagnose`` does.

    ``data`` is the set's directory (``recordings.yaml`` and one CSV per run); ``patch``
    defaults to the one its manifest names (``patchboard.diagnose(data="recordings")`` works),
    and ``catalogue`` to ``hypotheses/`` beside the patch (where there is none, the built-in
    lags and the patch's pots are the hypotheses). ``offsets`` (``"auto"``,
    ``"common"``, ``"per-run"``, ``"none"``), ``drift`` (``"auto"``, ``"on"``, ``"off"``),
    ``pots_fitted`` and ``validate`` (run names the fit never sees) are the CLI's options.
    ``progress(done, total, what)`` is called as the work goes on. With ``out`` the report's
    files are written there too (:meth:`Diagnosis.save`). The number of threads is rayon's:
    set ``RAYON_NUM_THREADS`` before the first call to limit it.
    """
    if data is None:
        raise TypeError("diagnose() needs data=, the recording set's directory")
    native = _native.diagnose(
        None if patch is None else _path(patch),
        _path(data),
        _mods(mods),
        _sets(set),
        catalogue=None if catalogue is None else _path(catalogue),
        offsets=offsets,
        drift=drift,
        pots=pots,
        pots_fitted=int(pots_fitted),
        validate=[str(v) for v in validate],
        progress=progress,
    )
    d = Diagnosis(native, out)
    if out is not None:
        d.save(out)
    return d


def synth(
    patch: PathLike,
    runs: PathLike,
    out: Optional[PathLike] = None,
    *,
    mods: Union[None, PathLike, Sequence[PathLike]] = None,
    set: Settings = None,
    noise: float = 0.0,
    coloured_noise: float = 0.0,
    noise_time: float = 1.0,
    lag: float = 0.0,
    lag_on: Optional[Mapping[str, float]] = None,
    offsets: Optional[Mapping[str, float]] = None,
    offset_spread: Optional[Mapping[str, float]] = None,
    drift: Optional[Mapping[str, float]] = None,
    bits: Optional[int] = None,
    start: float = 0.0,
    rate: float = 100.0,
    seed: int = 1,
    pots: str = "settings",
    as_frame: Optional[bool] = None,
) -> Dict[str, Any]:
    """Makes a recording set from a patch (its ``mods``/``set`` are the hidden effects) as a rig
    would record it, as ``patchboard synth`` does: the runs of manifest ``runs``, with noise
    (fraction of full scale), slow ``coloured_noise`` (RMS, fraction of full scale) of
    correlation time ``noise_time`` (s), lags (s), offsets, offset spreads and drifts per pen, quantisation
    to ``bits``, a late ``start``, any ``rate`` (Hz), all seeded.

    Gives each run by name: columns ``t`` and the recorded channels (and any command column),
    ``attrs["units"]``. With ``out``, writes the set there (``recordings.yaml`` naming the patch,
    one CSV per run), ready for :func:`diagnose`.
    """
    r = _native.synth(
        _path(patch),
        _path(runs),
        _mods(mods),
        _sets(set),
        out=None if out is None else _path(out),
        noise=float(noise),
        coloured_noise=float(coloured_noise),
        noise_time=float(noise_time),
        lag=float(lag),
        lag_on={str(k): float(v) for k, v in (lag_on or {}).items()},
        offsets={str(k): float(v) for k, v in (offsets or {}).items()},
        offset_spread={str(k): float(v) for k, v in (offset_spread or {}).items()},
        drift={str(k): float(v) for k, v in (drift or {}).items()},
        bits=None if bits is None else int(bits),
        start=float(start),
        rate=float(rate),
        seed=int(seed),
        pots=pots,
    )
    if out is not None:
        d = Path(out)
        d.mkdir(parents=True, exist_ok=True)
        for name, data in r["files"]:
            (d / name).write_bytes(data)
    result = {}
    for run_ in r["runs"]:
        columns: Dict[str, np.ndarray] = {"t": run_["t"]}
        columns.update(run_["channels"])
        columns.update(run_["columns"])
        units = {"t": "s"}
        units.update({c: r["units"][c] for c in run_["channels"] if c in r["units"]})
        attrs = {"run": run_["name"], "channels": list(run_["channels"]), "units": units}
        result[run_["name"]] = _table(columns, attrs, as_frame)
    return result
