"""The exceptions patchboard raises. The native module raises these very classes."""

from __future__ import annotations

from typing import Any, Dict, Iterable, List


class PatchboardError(Exception):
    """Anything patchboard could not do. `str(e)` is the text the CLI prints."""

    def __init__(self, message: str, diagnostics: Iterable[Dict[str, Any]] = ()):
        super().__init__(message)
        self.message = message
        #: Each mistake found: a dict with ``file``, ``line``, ``column`` (1-based),
        #: ``component``, ``message`` and ``help`` (``None`` where it has none).
        self.diagnostics: List[Dict[str, Any]] = [dict(d) for d in diagnostics]

    def __str__(self) -> str:
        return self.message


class PatchError(PatchboardError, ValueError):
    """Bad input, where the CLI exits with code 2: a patch, mod, parameter file, ``set=``
    value, run setting, recording set or catalogue that is wrong.

    The message is the located diagnostics as the CLI prints them
    (``error: FILE:LINE:COLUMN: component `id`: what is wrong`` and a ``help:`` line), every
    mistake at once; ``diagnostics`` has them as dicts (``file`` and ``line`` are ``None`` for
    a mistake located in no file, such as a bad ``set=`` value; ``line`` is 0, and the message
    names the file alone, for a file that cannot be read or is wrong as a whole).
    """


class RunError(PatchboardError, RuntimeError):
    """A run, a diagnosis or a recording that could not be made (the CLI's exit code 1)."""
