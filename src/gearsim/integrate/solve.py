"""solve(): the one boundary between Python and the compiled kernels.

The run is cut into chunks so that a progress bar can advance and Ctrl-C can stop it; the
kernel state is carried from chunk to chunk, so chunking does not change the result.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from gearsim.errors import InvalidArgumentError, SimulationDivergedError
from gearsim.integrate import kernels as kn
from gearsim.integrate.modal_form import modal_runner
from gearsim.integrate.tableau import TABLEAUS
from gearsim.model import layout
from gearsim.model.arrays import CompiledModel
from gearsim.model.blas import single_threaded_blas

__all__ = ["Solution", "etd_matrices", "sensor_dofs", "solve"]

CHUNK_SAMPLES = 4096


@dataclass(frozen=True)
class Solution:
    """Raw output of the integration.

    Attributes
    ----------
    acceleration : ndarray (n,)
        Acceleration of the (first) sensor DOF at each output sample [m/s^2].
    states : ndarray (n, 68) or None
        Displacements and velocities of every DOF at each output sample [m, rad, m/s, rad/s].
    sensor_dof : int
        Index of the (first) sensor DOF.
    channel_acceleration : ndarray (n, n_sensors) or None
        Acceleration of each sensor DOF, in the order of ``config.channels`` [m/s^2];
        column 0 is ``acceleration``.
    sensor_dofs : tuple of int
        Index of each sensor's DOF.
    """

    acceleration: np.ndarray
    states: np.ndarray | None
    sensor_dof: int
    channel_acceleration: np.ndarray | None = None
    sensor_dofs: tuple[int, ...] = ()


def etd_matrices(a: np.ndarray, inv_mass: np.ndarray, h: float) -> tuple[np.ndarray, ...]:
    """E = exp(hA), G1 = h phi1(hA) B, G2 = h phi2(hA) B with B = [0; M^-1] (68 x 34).

    Uses the augmented-matrix identity expm([[hA, I, 0], [0, 0, I], [0, 0, 0]]) =
    [[exp(hA), phi1(hA), phi2(hA)], ...] (Al-Mohy & Higham 2011, Sec. 2).

    Parameters
    ----------
    a : numpy.ndarray, shape (2n, 2n)
        State matrix of the linear part, states ``[q, dq/dt]`` [m, rad, m/s, rad/s]; 68 x 68
        for the 34-DOF model.
    inv_mass : numpy.ndarray, shape (n,)
        Inverse of the diagonal mass matrix [1/kg, 1/(kg m^2)].
    h : float
        Time step [s].

    Returns
    -------
    e_mat : numpy.ndarray, shape (2n, 2n)
        exp(hA) [-].
    g1, g2 : numpy.ndarray, shape (2n, n)
        h phi1(hA) B and h phi2(hA) B: the state change over one step of a constant and of a
        linearly varying force vector [N, N m], C-contiguous.
    """
    m = a.shape[0]
    n = inv_mass.shape[0]
    big = np.zeros((3 * m, 3 * m))
    big[:m, :m] = h * a
    big[:m, m : 2 * m] = np.eye(m)
    big[m : 2 * m, 2 * m :] = np.eye(m)
    ex = expm(big)
    e_mat = ex[:m, :m]
    phi1 = ex[:m, m : 2 * m]
    phi2 = ex[:m, 2 * m :]
    g1 = h * phi1[:, n:] * inv_mass[None, :]
    g2 = h * phi2[:, n:] * inv_mass[None, :]
    return np.ascontiguousarray(e_mat), np.ascontiguousarray(g1), np.ascontiguousarray(g2)


RUNAWAY_DISPLACEMENT_M = 1e-2
RUNAWAY_ROTATION_RAD = 1e3


def runaway_limits(model: CompiledModel) -> np.ndarray:
    """Displacement beyond which a run is declared divergent: 1 cm, or 1000 rad of twist.

    Parameters
    ----------
    model : CompiledModel
        The model; its DOF names (``theta_*`` are rotations) set each limit.

    Returns
    -------
    numpy.ndarray, shape (n,)
        Limit of each DOF's displacement: ``RUNAWAY_ROTATION_RAD`` [rad] for a rotation,
        ``RUNAWAY_DISPLACEMENT_M`` [m] otherwise.
    """
    names = model.dofs.names
    return np.array(
        [RUNAWAY_ROTATION_RAD if n.startswith("theta_") else RUNAWAY_DISPLACEMENT_M for n in names]
    )


def nonlinear_dofs(model: CompiledModel) -> np.ndarray:
    """DOF on which the kernel's nonlinear forces act: bearing stations, pedestals, gear
    bodies, and, for a varying speed, every inertia (its share of the nominal acceleration).

    Parameters
    ----------
    model : CompiledModel
        The compiled model (its bearing and mesh index tables and speed profile).

    Returns
    -------
    numpy.ndarray of int64, shape (n_nl,)
        Sorted, distinct DOF indices [-]: the columns of the ETD force matrices the kernel
        needs.
    """
    idx = set(model.bear_i[:, : layout.BI_YP + 1].ravel().tolist()) | set(model.mesh_i.tolist())
    if np.any(model.ang_tab[:, 2] != 0.0):
        idx |= set(np.flatnonzero(model.f_alpha).tolist())
    return np.array(sorted(idx), dtype=np.int64)


def sensor_dofs(model: CompiledModel) -> tuple[np.ndarray, np.ndarray]:
    """The DOF of each accelerometer of ``config.channels`` and its row of A.

    Parameters
    ----------
    model : CompiledModel

    Returns
    -------
    dofs : numpy.ndarray of int64, shape (n_sensors,)
        Vertical: the sprung mass ``y_casing``; horizontal: the housing's ``x_casing`` where
        it has a horizontal resonance, else the pedestal ``x_pedestal``.
    rows : numpy.ndarray, shape (n_sensors, 68)
        The rows of A that give each DOF's acceleration from the state, C-contiguous.
    """
    n = model.dofs.n
    dofs = []
    for channel in model.config.channels:
        quantity = "y_casing" if channel.direction == "vertical" else "x_pedestal"
        if channel.direction == "horizontal" and f"x_casing{channel.bearing}" in model.dofs.names:
            quantity = "x_casing"
        dofs.append(model.dofs.bearing(channel.bearing, quantity))
    rows = np.ascontiguousarray(np.stack([model.a_matrix[n + d, :] for d in dofs]))
    return np.array(dofs, dtype=np.int64), rows


def solve(
    model: CompiledModel,
    progress: Callable[[int], None] | None = None,
) -> Solution:
    """Integrate ``model`` from its equilibrium over the settling interval and the output.

    Parameters
    ----------
    model : CompiledModel
        A ready model (equilibrium, fault and linearisation computed), as
        ``compile_model(config)`` returns it.
    progress : callable, optional
        Called with the number of output samples just completed, after each chunk.

    Returns
    -------
    Solution
        The sensor's acceleration at each of the ``config.sampling.samples`` output samples
        [m/s^2], and every DOF's state when ``sensor.record_states`` is set.

    Raises
    ------
    InvalidArgumentError
        If ``model`` is not ready (no equilibrium, fault or linearisation yet).
    SimulationDivergedError
        On NaN or runaway displacement, with the simulated time reached.
    """
    if not model.is_ready:
        raise InvalidArgumentError("model: no equilibrium yet; build it with compile_model(config)")
    config = model.config
    fs = config.sampling.fs_hz
    n_out = config.sampling.samples
    substeps = config.integration_substeps
    h = 1.0 / (fs * substeps)
    dofs, sensor_rows = sensor_dofs(model)
    record = config.sensor.record_states
    n_state = model.y0.shape[0]
    limit = runaway_limits(model)
    params = model.params()

    if config.solver.method == "etdrk3":
        with single_threaded_blas():
            run = modal_runner(model, h, substeps, tuple(dofs.tolist()), limit, record)
    elif config.solver.method == "etdrk2":
        with single_threaded_blas():
            e_mat, g1_full, g2_full = etd_matrices(model.a_matrix, model.inv_mass, h)
            const_step = g1_full @ model.f_const
        nl_dofs = nonlinear_dofs(model)
        # Transposed (n_nl, 68): the kernel applies them column by column.
        g1 = np.ascontiguousarray(g1_full[:, nl_dofs].T)
        g2 = np.ascontiguousarray(g2_full[:, nl_dofs].T)

        def run(y: np.ndarray, t0: float, count: int, acc: np.ndarray, st: np.ndarray) -> tuple:
            return kn.run_etdrk2(
                y,
                t0,
                h,
                substeps,
                count,
                e_mat,
                g1,
                g2,
                nl_dofs,
                const_step,
                sensor_rows,
                dofs,
                model.inv_mass,
                params,
                acc,
                st,
                record and st.shape[0] > 0,
                limit,
            )
    else:
        tab = TABLEAUS[config.solver.method]

        def run(y: np.ndarray, t0: float, count: int, acc: np.ndarray, st: np.ndarray) -> tuple:
            return kn.run_explicit_rk(
                y,
                t0,
                h,
                substeps,
                count,
                tab.a,
                tab.b,
                tab.c,
                model.a_matrix,
                sensor_rows,
                dofs,
                model.inv_mass,
                params,
                acc,
                st,
                record and st.shape[0] > 0,
                limit,
            )

    y = model.y0.copy()
    empty = np.zeros((0, n_state))
    # Settling interval, not recorded, then the output.
    _advance(
        run, y, model.t_start_s, fs, np.empty((model.n_settle, dofs.shape[0])), None, empty, None
    )
    acceleration = np.empty((n_out, dofs.shape[0]))
    states = np.empty((n_out, n_state)) if record else None
    _advance(run, y, 0.0, fs, acceleration, states, empty, progress)
    return Solution(
        acceleration=np.ascontiguousarray(acceleration[:, 0]),
        states=states,
        sensor_dof=int(dofs[0]),
        channel_acceleration=acceleration,
        sensor_dofs=tuple(dofs.tolist()),
    )


def _advance(
    run: Callable[..., tuple],
    y: np.ndarray,
    t_first: float,
    fs: float,
    acceleration: np.ndarray,
    states: np.ndarray | None,
    empty: np.ndarray,
    progress: Callable[[int], None] | None,
) -> None:
    """Integrate ``y`` in place over ``acceleration.size`` samples from ``t_first``, chunk by
    chunk (so that Ctrl-C and the progress bar get a turn between chunks)."""
    n = acceleration.shape[0]
    done = 0
    while done < n:
        count = min(CHUNK_SAMPLES, n - done)
        st = states[done : done + count] if states is not None else empty
        status, t_reached = run(
            y, t_first + done / fs, count, acceleration[done : done + count], st
        )
        _check(status, t_reached)
        done += count
        if progress is not None:
            progress(count)


def _check(status: int, t_reached: float) -> None:
    if status != kn.STATUS_OK:
        raise SimulationDivergedError(
            f"simulation diverged at t = {t_reached:.6f} s (NaN or runaway displacement); "
            "increase solver.substeps or check the configuration",
            time_s=t_reached,
        )
    if not math.isfinite(t_reached):
        raise SimulationDivergedError("simulation time is not finite", time_s=t_reached)
