"""Static equilibrium of the full nonlinear model, and the bearings' linearised stiffness.

At the start time the shafts, gears, pedestals and casing masses sit where the Hertzian
contacts, the mesh (at its stiffness and transmission error of that instant), the torques
and gravity balance, with every velocity zero; integration from there has zero acceleration
at the first instant, so no start-up transient is injected. The rigid-body rotation of the
torsional chain is fixed by theta_flywheel1 = 0 (the drive torque balances the load, so the
remaining equation holds by itself).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from gearsim.errors import GearsimError
from gearsim.model import forces, layout
from gearsim.model.arrays import CompiledModel
from gearsim.model.assembly import linear_stiffness

__all__ = ["linearise_bearings", "solve_static_equilibrium", "static_residual_n"]

_LENGTH_SCALE = 1e-6  # unknowns are solved in micrometres / microradians


def static_residual_n(
    model: CompiledModel, q: np.ndarray, t: float, fault_i: np.ndarray | None = None
) -> np.ndarray:
    """Net static force on every DOF at displacement ``q`` and time ``t`` [N, N m]."""
    return _forces(model, q, t, model.f_const, fault_i) - model.structure.stiffness @ q


def _forces(
    model: CompiledModel,
    q: np.ndarray,
    t: float,
    f_const: np.ndarray,
    fault_i: np.ndarray | None = None,
) -> np.ndarray:
    """Full physical contact, mesh and constant forces at rest at ``q`` [N, N m]."""
    n = q.shape[0]
    f = np.zeros(n)
    y = np.concatenate([q, np.zeros(n)])
    params = list(model.params())
    if fault_i is not None:
        params[layout.P_FAULT_I] = fault_i
    forces.nonlinear_force(y, t, f, f_const, tuple(params), False)
    return f


def _linear_guess(model: CompiledModel) -> np.ndarray:
    """Solution with every bearing replaced by a 1.5e8 N/m spring: a starting point."""
    n = model.structure.mass.shape[0]
    k = linear_stiffness(
        model.structure,
        model.mesh_f[layout.MF_K_MEAN],
        model.bear_i,
        np.tile(1.5e8 * np.eye(2), (model.bear_i.shape[0], 1, 1)),
    )
    free = np.arange(1, n)
    q = np.zeros(n)
    q[free] = np.linalg.solve(k[np.ix_(free, free)], model.f_const[free])
    return q


def solve_static_equilibrium(
    model: CompiledModel, t: float, q_guess: np.ndarray | None = None
) -> np.ndarray:
    """Displacements (n,) at which every static force balances at time ``t`` [m, rad].

    From ``q_guess``, or from the linear guess; where that fails on a model with positive
    clearances (a spall that lifts the last loaded ball of a lightly loaded shaft), by a
    continuation from the same model with the clearances closed.

    Raises
    ------
    GearsimError
        If the nonlinear solve does not converge (e.g. a clearance so large that a shaft
        has no support).
    """
    try:
        return _solve(model, t, _linear_guess(model) if q_guess is None else q_guess.copy())
    except GearsimError:
        clearance = model.bear_f[:, layout.BF_CLEARANCE]
        if not np.any(clearance > 0.0):
            raise
    return _solve_by_clearance_steps(model, t)


def _solve_by_clearance_steps(model: CompiledModel, t: float) -> np.ndarray:
    """The equilibrium of a model with positive clearances, reached from its preloaded twin.

    Within a clearance the linear guess leaves a shaft where no ball touches, so the contact
    stiffness is zero and Newton has no direction. With the clearances closed every loaded
    ball touches; they are then opened step by step, each solve starting from the last (a
    continuation in the clearance), from eighths of the way down to 1/512 where a step
    fails (a ball leaving contact on a lightly loaded shaft).
    """
    target = model.bear_f[:, layout.BF_CLEARANCE].copy()
    start = np.minimum(target, 0.0)
    q = _linear_guess(model)
    done, step = 0.0, 1.0 / 8.0
    while True:
        fraction = min(done + step, 1.0)
        bear_f = model.bear_f.copy()
        bear_f[:, layout.BF_CLEARANCE] = start + fraction * (target - start)
        try:
            q = _solve(replace(model, bear_f=bear_f), t, q)
        except GearsimError:
            step /= 2.0
            if step < 1.0 / 512.0:
                raise
            continue
        if fraction >= 1.0:
            return q
        done = fraction


def _solve(model: CompiledModel, t: float, q0: np.ndarray) -> np.ndarray:
    """Newton from ``q0``; raises GearsimError where it does not converge."""
    n = model.structure.mass.shape[0]
    free = np.arange(1, n)  # theta_flywheel1 fixed: the rigid-body rotation
    force_scale = max(1.0, float(np.abs(model.f_const).max()))

    def residual(x: np.ndarray) -> np.ndarray:
        q = q0.copy()
        q[free] = x * _LENGTH_SCALE
        return static_residual_n(model, q, t)[free] / force_scale

    x = _newton(residual, q0[free] / _LENGTH_SCALE)
    q = q0.copy()
    q[free] = x * _LENGTH_SCALE
    worst = float(np.abs(static_residual_n(model, q, t)).max())
    if not np.all(np.isfinite(q)) or worst > 1e-6 * force_scale:
        raise GearsimError(
            f"static equilibrium not found (largest residual {worst:.3g} N): check bearing "
            "clearance_m and loads"
        )
    return q


def _newton(
    residual: Callable[[np.ndarray], np.ndarray], x0: np.ndarray, max_iter: int = 50
) -> np.ndarray:
    """Newton's method with a central-difference Jacobian, reused while it works, and step
    halving.

    The problem is small (33 unknowns) and smooth (every ball is in contact under preload, and
    where one is not, the Hertz law is C^1), so the iteration converges in a few steps. The
    Jacobian costs 66 residuals; it is kept from one step to the next as long as each step
    divides the residual by at least 4 (the chord method), and rebuilt otherwise. This avoids
    importing scipy.optimize, which would double the start-up time.
    """
    x = x0.copy()
    r = residual(x)
    eps = 1e-4
    jac: np.ndarray | None = None
    fresh = False
    for _ in range(max_iter):
        norm = float(np.linalg.norm(r))
        if norm == 0.0:
            break
        if jac is None:
            jac = np.empty((r.size, x.size))
            for j in range(x.size):
                dx = np.zeros_like(x)
                dx[j] = eps
                jac[:, j] = (residual(x + dx) - residual(x - dx)) / (2 * eps)
            fresh = True
        step = np.linalg.lstsq(jac, -r, rcond=None)[0]
        for _halving in range(30):
            trial = residual(x + step)
            if np.linalg.norm(trial) < norm:
                break
            step *= 0.5
        x = x + step
        if np.max(np.abs(step)) < 1e-10:
            break
        if np.linalg.norm(trial) > 0.25 * norm and not fresh:
            jac = None  # the old Jacobian no longer helps: rebuild it
        fresh = False
        r = trial
    return x


def linearise_bearings(model: CompiledModel, q: np.ndarray, t: float) -> np.ndarray:
    """Contact stiffness of each healthy bearing about ``q``, shape (n_bearings, 2, 2) [N/m].

    The Jacobian of the ball forces on the pedestal with respect to the shaft-to-pedestal
    displacement, by central differences, averaged over eight cage positions across one
    ball pitch (the stiffness varies as the balls pass).
    """
    n = q.shape[0]
    no_fault = np.zeros_like(model.fault_i)
    zeros = np.zeros(n)
    n_bear = model.bear_i.shape[0]
    out = np.zeros((n_bear, 2, 2))
    step = 1e-9
    for b in range(n_bear):
        xs, ys = model.bear_i[b, layout.BI_XS], model.bear_i[b, layout.BI_YS]
        xp, yp = model.bear_i[b, layout.BI_XP], model.bear_i[b, layout.BI_YP]
        omega_out = forces.shaft_motion(t, model.ang_tab, model.ang_f)[1]
        cage_rad_s = abs(model.bear_f[b, layout.BF_CAGE_RATIO]) * omega_out
        pitch_time = 2.0 * math.pi / max(cage_rad_s, 1e-12)
        pitch_time /= model.bear_i[b, layout.BI_NBALLS]
        for k in range(8):
            tk = t + pitch_time * k / 8.0
            for col, dof in enumerate((xs, ys)):
                pedestal_forces = []
                for sgn in (1.0, -1.0):
                    qq = q.copy()
                    qq[dof] += sgn * step
                    # Only the ball contacts act on a pedestal among the kernel's forces.
                    f = _forces(model, qq, tk, zeros, no_fault)
                    pedestal_forces.append(np.array([f[xp], f[yp]]))
                out[b, :, col] += (pedestal_forces[0] - pedestal_forces[1]) / (2 * step) / 8.0
    return out
