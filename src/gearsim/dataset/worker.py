"""What a worker process runs for one case: ``run_case`` and the ``CaseResult`` it sends back.

The pool pickles ``run_case`` by reference, so a worker imports the module that defines it.
This module is kept apart from the planning and storage code (``runner``, ``plan``,
``spec``, ``storage``) so that a worker imports only what a case needs: the configuration
classes, to unpickle the case, and the simulator, on the first call. The worker's memory is
then the simulator's (numpy, numba and LLVM, scipy.linalg, pydantic; see docs/performance.md,
"Memory of a worker") and not also that of code which only the parent runs.
"""

from __future__ import annotations

import resource
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from gearsim.dataset.backends import resolve_simulator
from gearsim.dataset.channels import CHANNELS

if TYPE_CHECKING:
    from gearsim.config import SimulationConfig

__all__ = ["CaseResult", "run_case"]


@dataclass(frozen=True)
class CaseResult:
    """What a worker sends back for one case.

    Attributes
    ----------
    index : int
        Case index [-].
    status : {'ok', 'failed'}
    error : str
        One line, ``ErrorType: message``, empty when ok.
    arrays : dict of str to ndarray
        The stored channels (empty when failed).
    wall_time_s : float
        Time the simulation took [s].
    peak_rss_bytes : int
        Peak resident memory of the worker process so far [bytes].
    anonymous_bytes : int
        The worker's own memory after the case [bytes]: its anonymous pages (heap, arrays,
        compiled code), without the shared libraries' file pages, which every worker maps
        from one copy in the page cache; 0 where ``/proc`` is not available.
    """

    index: int
    status: str
    error: str
    arrays: dict[str, Any]
    wall_time_s: float
    peak_rss_bytes: int
    anonymous_bytes: int = 0


def _proc_bytes(path: str, field: str) -> int | None:
    """The value of ``field`` (a line ``field: N kB``) in the Linux ``/proc`` file ``path``
    [bytes]; None where the file or the field is missing."""
    try:
        with open(path, encoding="ascii") as lines:
            for line in lines:
                key, _, rest = line.partition(":")
                if key == field:
                    return int(rest.split()[0]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return None


def _peak_rss_bytes() -> int:
    """Peak resident memory of this process since it started [bytes].

    On Linux the high-water mark of its own address space (``VmHWM`` in
    ``/proc/self/status``). ``ru_maxrss`` is not used there: Linux carries it across
    ``exec``, so a spawned pool worker would report at least its parent's resident memory
    at the moment it was started (the dataset parent's, with its storage libraries loaded),
    whatever the worker itself uses. Elsewhere ``ru_maxrss``.
    """
    peak = _proc_bytes("/proc/self/status", "VmHWM")
    if peak is not None:
        return peak
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return int(rss if sys.platform == "darwin" else rss * 1024)


def _anonymous_bytes() -> int:
    """Anonymous memory of this process now [bytes] (Linux ``/proc/self/smaps_rollup``).

    Resident memory (RSS) also counts the pages of shared libraries mapped from the page
    cache: one copy for all processes, and how many of its pages a process maps depends on
    the state of the page cache (the same ``libllvmlite.so`` measured 36 or 96 MiB resident
    on one host, a fresh copy against the copy in use). The anonymous pages are what each
    worker adds. Returns 0 where the file is missing (not Linux).
    """
    anonymous = _proc_bytes("/proc/self/smaps_rollup", "Anonymous")
    return 0 if anonymous is None else anonymous


def _channel(signal: Any, name: str) -> Any:
    """A stored channel: a ``Signal`` attribute (``CHANNELS``) or a named accelerometer."""
    if name in CHANNELS:
        return getattr(signal, name)
    return signal.channel_acceleration[:, signal.channel_names.index(name)]


def run_case(
    index: int,
    config: SimulationConfig,
    channels: tuple[str, ...],
    dtype: str,
    simulator: Callable[..., Any] | None = None,
) -> CaseResult:
    """Simulate one case; never raises for a failing case, it reports the error instead.

    Parameters
    ----------
    index : int
        Case index [-].
    config : SimulationConfig
        The case's validated configuration (its seed included).
    channels : tuple of str
        Signal attributes to return ('acceleration', 'clean_acceleration', 'tacho'), or the
        names of accelerometers of ``config.sensors`` (their signals with noise).
    dtype : {'float32', 'float64'}
        Storage type, applied here so less data travels back.
    simulator : callable, optional
        ``simulator(config, progress=False) -> Signal``; default ``gearsim.simulate.simulate``.

    Returns
    -------
    CaseResult
        Status ``ok`` with one array of shape ``(config.sampling.samples,)`` per channel
        (``acceleration`` and ``clean_acceleration`` [m/s^2], ``tacho`` [V]), or ``failed``
        with no arrays and the error in one line (a wrong shape or non-finite samples count
        as failures); the wall time [s] and the worker's memory [bytes] either way.
    """
    import numpy as np

    start = time.perf_counter()
    try:
        signal = resolve_simulator(simulator)(config, progress=False)
        arrays = {name: np.asarray(_channel(signal, name), dtype=dtype) for name in channels}
        expected = config.sampling.samples
        for name, data in arrays.items():
            if data.shape != (expected,):
                raise ValueError(f"{name} has shape {data.shape}, expected ({expected},)")
            if not np.all(np.isfinite(data)):
                raise ValueError(f"{name} has non-finite samples")
    except Exception as exc:  # a failing case is recorded, the run goes on
        message = " ".join(str(exc).split()) or "no message"
        time_s = getattr(exc, "time_s", None)
        if time_s is not None and "t =" not in message:
            message += f" (at t = {time_s:g} s)"
        return CaseResult(
            index,
            "failed",
            f"{type(exc).__name__}: {message}",
            {},
            time.perf_counter() - start,
            _peak_rss_bytes(),
            _anonymous_bytes(),
        )
    elapsed = time.perf_counter() - start
    return CaseResult(index, "ok", "", arrays, elapsed, _peak_rss_bytes(), _anonymous_bytes())
