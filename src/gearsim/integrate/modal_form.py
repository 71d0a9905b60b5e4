"""The model in modal coordinates, and the matrices of the modal ETDRK3 step.

The linearised system y' = A y + B u(w, t) is written in the eigenvector basis of A: every
vibration mode is one complex coordinate z_k with z_k' = lambda_k z_k + (input), so that
exp(hA) becomes a product by one complex number per mode. The rigid-body rotation of the
drive train (a double zero eigenvalue with a single eigenvector: a Jordan block) keeps a small
real block of its own.

The nonlinear forces enter through few numbers: the reduced inputs ``u`` (per bearing the
contact force (f_x, f_y), the mesh force, the unbalance forces, the speed-change inertia, the
constant loads) act on the DOF through the fixed columns of ``B`` (``input_matrix``), and they
depend on the state only through the reduced outputs ``w`` (per bearing the shaft-pedestal
deflection (dx, dy), the mesh deflection; ``output_matrix``). Every product of the step is
therefore with a matrix of 9 or so rows or columns, instead of the dense 68 x 68 exp(hA).

The scheme is the third-order exponential Runge-Kutta method of Cox & Matthews (2002,
Eq. 26, "ETDRK3"), with nodes at 0, h/2 and h:

    Z2 = exp(hA/2) y + h/2 phi1(hA/2) N1
    Z3 = exp(hA) y + h phi1(hA) (2 N2 - N1)
    y+ = exp(hA) y + h [b1(hA) N1 + b2(hA) N2 + b3(hA) N3]

with b1 = phi1 - 3 phi2 + 4 phi3, b2 = 4 phi2 - 8 phi3, b3 = 4 phi3 - phi2 and
N_i = B u(w(Z_i), t + c_i h). The stage outputs are linear in the state and in the earlier
inputs: w(Z2) = Cw exp(hA/2) y + D21 u1, and so on; these maps are what the kernel reads.

References
----------
.. [1] S.M. Cox, P.C. Matthews (2002), Exponential time differencing for stiff systems,
   J. Comput. Phys. 176, 430-455, Eq. 26.
.. [2] M. Hochbruck, A. Ostermann (2010), Exponential integrators, Acta Numerica 19,
   209-286, Sec. 2.3 (the phi functions).
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from gearsim.config.errors import ConfigError
from gearsim.integrate.etd_modal import run_etdrk3_modal
from gearsim.model import layout
from gearsim.model.compile import CompiledModel
from gearsim.model.reduced_layout import (
    U_ALPHA,
    U_CONST,
    U_MESH,
    U_SIZE,
    U_UNB,
    W_MESH,
    W_SIZE,
)

__all__ = [
    "U_ALPHA",
    "U_CONST",
    "U_MESH",
    "U_SIZE",
    "ModalBasis",
    "ModalStep",
    "cached_modal_step",
    "input_matrix",
    "modal_basis",
    "modal_runner",
    "modal_step",
    "output_matrix",
    "phi_functions",
]


#: Eigenvalues below this fraction of the largest form the rigid-body block [-].
RIGID_FRACTION = 1e-8


@dataclass(frozen=True)
class ModalBasis:
    """A real basis of the state space in which A is block diagonal.

    The real modal state is X = [x0 (n0), Re z (m), Im z (m)]; y = T X.

    Attributes
    ----------
    lam : ndarray, complex (m,)
        One eigenvalue of each complex pair (positive imaginary part) and every real
        eigenvalue [1/s].
    j0 : ndarray (n0, n0)
        A on the rigid-body subspace (nilpotent) [1/s].
    t : ndarray (68, n0 + 2m)
        Real basis: y = t @ X.
    t_inv : ndarray (n0 + 2m, 68)
        Its inverse: X = t_inv @ y.
    """

    lam: np.ndarray
    j0: np.ndarray
    t: np.ndarray
    t_inv: np.ndarray

    @property
    def n0(self) -> int:
        """Size of the rigid-body block [-]."""
        return self.j0.shape[0]

    def op(self, coef: np.ndarray, block: np.ndarray) -> np.ndarray:
        """The real matrix of "multiply mode k by coef[k], the rigid block by ``block``" in
        the coordinates X."""
        n0, m = self.n0, self.lam.shape[0]
        out = np.zeros((n0 + 2 * m, n0 + 2 * m))
        out[:n0, :n0] = block
        r = np.arange(m)
        out[n0 + r, n0 + r] = coef.real
        out[n0 + r, n0 + m + r] = -coef.imag
        out[n0 + m + r, n0 + r] = coef.imag
        out[n0 + m + r, n0 + m + r] = coef.real
        return out


def modal_basis(a: np.ndarray) -> ModalBasis:
    """Block-diagonalise the state matrix ``a`` (68 x 68) by its eigenvectors.

    The eigenvalues near zero (the free rotation of the drive train: a 2 x 2 Jordan block,
    defective) are kept together as a real invariant subspace, the null space of A^2; the
    other eigenvectors are well conditioned and taken one per complex pair.

    Raises
    ------
    ValueError
        If the eigenvector basis is too ill-conditioned for the modal step (condition
        number above 1e10).
    """
    lam, vec = np.linalg.eig(a)
    scale = np.max(np.abs(lam))
    small = np.abs(lam) < RIGID_FRACTION * scale
    n_small = int(np.count_nonzero(small))
    n = a.shape[0] // 2
    if n_small % 2:
        raise ValueError(f"odd number ({n_small}) of eigenvalues at zero")
    # The free motions: q = r p with K r = 0 and C r = 0, so that [r; 0] and [0; r] span an
    # invariant subspace (A [r; 0] = 0, A [0; r] = [r; 0]). r: the right singular vectors
    # of the lower blocks of A with the n_small / 2 smallest singular values.
    _, _, vt = np.linalg.svd(np.vstack([a[n:, :n], a[n:, n:]]))
    r = vt[vt.shape[0] - n_small // 2 :, :].T
    w0 = np.zeros((2 * n, n_small))
    w0[:n, : n_small // 2] = r
    w0[n:, n_small // 2 :] = r
    if n_small and np.linalg.norm(a @ w0 - w0 @ (w0.T @ a @ w0)) > 1e-8 * scale:
        raise ValueError("the eigenvalues at zero do not belong to free rigid-body motions")
    rest = ~small
    is_real = rest & (np.abs(lam.imag) <= 1e-12 * scale)
    upper = rest & (lam.imag > 1e-12 * scale)
    keep = np.flatnonzero(upper | is_real)
    factor = np.where(is_real[keep], 1.0, 2.0)  # y = sum of factor * Re(v z)
    # Full complex basis [w0, v_rest] and its inverse; the rows of the kept modes map y to z.
    order_rest = np.flatnonzero(rest)
    basis = np.hstack([w0.astype(complex), vec[:, order_rest]])
    cond = np.linalg.cond(basis)
    if not np.isfinite(cond) or cond > 1e10:
        raise ValueError(f"eigenvector basis too ill-conditioned for the modal form ({cond:.1e})")
    inv = np.linalg.inv(basis)
    n0 = w0.shape[1]
    rows = {int(k): n0 + i for i, k in enumerate(order_rest)}
    z_rows = inv[[rows[int(k)] for k in keep], :]
    v_keep = vec[:, keep] * factor[None, :]
    t = np.hstack([w0, v_keep.real, -v_keep.imag])
    t_inv = np.vstack([inv[:n0, :].real, z_rows.real, z_rows.imag])
    j0 = t_inv[:n0, :] @ a @ w0 if n0 else np.zeros((0, 0))
    return ModalBasis(lam=lam[keep], j0=j0, t=t, t_inv=t_inv)


def phi_functions(z: np.ndarray, k_max: int = 3) -> np.ndarray:
    """phi_0 .. phi_kmax of each complex number in ``z``: shape (k_max + 1, len(z)).

    phi_0(z) = exp(z), phi_{k+1}(z) = (phi_k(z) - 1/k!) / z, phi_k(0) = 1/k!. For |z| < 1 a
    Taylor series (30 terms: error below 1e-30), otherwise the recurrence, which loses no
    digits there.
    """
    z = np.asarray(z, dtype=complex)
    out = np.empty((k_max + 1, z.shape[0]), dtype=complex)
    for i, zi in enumerate(z):
        if abs(zi) < 1.0:
            for k in range(k_max + 1):
                term = 1.0 / math.factorial(k) + 0j
                acc = term
                for j in range(1, 31):
                    term = term * zi / (j + k)
                    acc += term
                out[k, i] = acc
        else:
            out[0, i] = np.exp(zi)
            for k in range(k_max):
                out[k + 1, i] = (out[k, i] - 1.0 / math.factorial(k)) / zi
    return out


def _block_phis(j0: np.ndarray, h: float, k_max: int = 3) -> list[np.ndarray]:
    """phi_0 .. phi_kmax of h j0 (a small real block), from one augmented exponential."""
    n0 = j0.shape[0]
    big = np.zeros(((k_max + 1) * n0, (k_max + 1) * n0))
    big[:n0, :n0] = h * j0
    for k in range(k_max):
        big[k * n0 : (k + 1) * n0, (k + 1) * n0 : (k + 2) * n0] = np.eye(n0)
    ex = expm(big) if n0 else big
    return [ex[:n0, k * n0 : (k + 1) * n0] for k in range(k_max + 1)]


def input_matrix(model: CompiledModel) -> np.ndarray:
    """B (68 x U_SIZE): the accelerations [m/s^2, rad/s^2] of unit reduced inputs.

    Bearing b's force (f_x, f_y) acts on its pedestal and, opposite, on its shaft station;
    the mesh force F along the line of action (-r_bp F on the pinion's rotation, r_bg F on
    the gear's, +F on y_pinion, -F on y_gear); the unbalance forces on the gear bodies; the
    output shaft's acceleration through the inertia coefficients; the constant loads. These
    are the forces of ``gearsim.model.forces._state_forces`` with the reduced inputs factored out.
    """
    n = model.dofs.n
    f = np.zeros((n, U_SIZE))
    for b in range(model.bear_i.shape[0]):
        xs, ys, xp, yp = (int(model.bear_i[b, k]) for k in range(4))
        f[xs, 2 * b] -= 1.0
        f[xp, 2 * b] += 1.0
        f[ys, 2 * b + 1] -= 1.0
        f[yp, 2 * b + 1] += 1.0
    mi, mf = model.mesh_i, model.mesh_f
    f[mi[layout.MI_THETA_P], U_MESH] -= mf[layout.MF_RBP]
    f[mi[layout.MI_THETA_G], U_MESH] += mf[layout.MF_RBG]
    f[mi[layout.MI_Y_P], U_MESH] += 1.0
    f[mi[layout.MI_Y_G], U_MESH] -= 1.0
    f[mi[layout.MI_X_P], U_UNB] += 1.0
    f[mi[layout.MI_Y_P], U_UNB + 1] += 1.0
    f[mi[layout.MI_X_G], U_UNB + 2] += 1.0
    f[mi[layout.MI_Y_G], U_UNB + 3] += 1.0
    f[:, U_ALPHA] = model.f_alpha
    f[:, U_CONST] = model.f_const
    b_mat = np.zeros((2 * n, U_SIZE))
    b_mat[n:, :] = f * model.inv_mass[:, None]
    return b_mat


def output_matrix(model: CompiledModel) -> np.ndarray:
    """Cw (W_SIZE x 68): the reduced outputs, w = Cw y [m].

    Per bearing the shaft-station displacement minus the pedestal's, (dx, dy); then the mesh
    deflection r_bp theta_p - r_bg theta_g - y_p + y_g (Eq. 24's delta).
    """
    n = model.dofs.n
    c = np.zeros((W_SIZE, 2 * n))
    for b in range(model.bear_i.shape[0]):
        xs, ys, xp, yp = (int(model.bear_i[b, k]) for k in range(4))
        c[2 * b, xs] += 1.0
        c[2 * b, xp] -= 1.0
        c[2 * b + 1, ys] += 1.0
        c[2 * b + 1, yp] -= 1.0
    mi, mf = model.mesh_i, model.mesh_f
    c[W_MESH, mi[layout.MI_THETA_P]] += mf[layout.MF_RBP]
    c[W_MESH, mi[layout.MI_THETA_G]] -= mf[layout.MF_RBG]
    c[W_MESH, mi[layout.MI_Y_P]] -= 1.0
    c[W_MESH, mi[layout.MI_Y_G]] += 1.0
    return c


def active_inputs(model: CompiledModel) -> np.ndarray:
    """Indices of the reduced inputs that can be non-zero for ``model`` (the unbalance and
    the speed-change inertia only where present)."""
    idx = [*range(2 * model.bear_i.shape[0]), U_MESH]
    mf = model.mesh_f
    if mf[layout.MF_UNB_IN] != 0.0 or mf[layout.MF_UNB_OUT] != 0.0:
        idx += [U_UNB, U_UNB + 1, U_UNB + 2, U_UNB + 3]
    if np.any(model.ang_tab[:, 2] != 0.0):
        idx.append(U_ALPHA)
    idx.append(U_CONST)
    return np.array(idx, dtype=np.int64)


@dataclass(frozen=True)
class ModalStep:
    """Everything the modal ETDRK3 kernel reads for one model and step h.

    X is the real modal state (``ModalBasis``); ``u`` the active reduced inputs (n_u of them,
    ``inputs`` gives their slots); ``w`` the reduced outputs.

    Attributes
    ----------
    inputs : ndarray of int (n_u,)
    w_map : ndarray (n_x, W_SIZE)
        The map of X to w(y), w = w_map.T @ X (row k holds the coefficients of X[k]).
    w_maps : ndarray (n_x, 2 * W_SIZE)
        The map of X to [Cw exp(hA/2) y, Cw exp(hA) y], the free parts of the outputs at
        the later nodes.
    db_maps : ndarray (3 n_u, W_SIZE)
        w(y+) = Cw exp(hA) y + db_maps.T @ [u1, u2, u3].
    d_stages : ndarray (3, 2 n_u, W_SIZE)
        Stage outputs per unit input of the earlier stages: w(Z2) = (free part) +
        d_stages[1, :n_u].T u1, w(Z3) = (free part) + d_stages[2].T [u1, u2] (Cox & Matthews'
        a_21, a_31, a_32 mapped to the outputs); d_stages[0] is zero.
    e1r, e1i : ndarray (m,)
        exp(h lambda) of the diagonal modes.
    e0 : ndarray (n0, n0)
        exp(h J0) of the rigid block.
    b_maps : ndarray (3 n_u, n_x)
        X+ = exp(hJ) X + b_maps.T @ [u1, u2, u3].
    acc_x : ndarray (n_sensors, n_x)
    acc_u : ndarray (n_sensors, n_u)
        Acceleration of sensor q = acc_x[q] . X + acc_u[q] . u1 [m/s^2].
    t : ndarray (68, n_x)
    t_inv : ndarray (n_x, 68)
        y = t X and back.
    y_maps : ndarray (n_x, 68)
        ``t`` transposed, for column-wise products.
    """

    inputs: np.ndarray
    w_map: np.ndarray
    w_maps: np.ndarray
    db_maps: np.ndarray
    d_stages: np.ndarray
    e1r: np.ndarray
    e1i: np.ndarray
    e0: np.ndarray
    b_maps: np.ndarray
    acc_x: np.ndarray
    acc_u: np.ndarray
    t: np.ndarray
    t_inv: np.ndarray
    y_maps: np.ndarray


def modal_step(
    model: CompiledModel,
    h: float,
    sensor_dofs: int | Sequence[int],
    basis: ModalBasis | None = None,
) -> ModalStep:
    """The matrices of the modal ETDRK3 step of length ``h`` [s] for ``model``.

    Parameters
    ----------
    model : CompiledModel
    h : float
        Step [s].
    sensor_dofs : int or sequence of int
        DOFs whose accelerations are the outputs, one row of ``acc_x`` and ``acc_u`` each.
    basis : ModalBasis, optional
        ``modal_basis(model.a_matrix)``, when already at hand.
    """
    if basis is None:
        basis = modal_basis(model.a_matrix)
    n = model.dofs.n
    inputs = active_inputs(model)
    bx = basis.t_inv @ input_matrix(model)[:, inputs]  # (n_x, n_u)
    cw = output_matrix(model) @ basis.t  # (W, n_x)
    full = phi_functions(h * basis.lam)
    half = phi_functions(0.5 * h * basis.lam)
    blk = _block_phis(basis.j0, h)
    blk_half = _block_phis(basis.j0, 0.5 * h)
    p0, p1, p2, p3 = full
    e_half = basis.op(half[0], blk_half[0])
    e_full = basis.op(p0, blk[0])
    a21 = basis.op(0.5 * h * half[1], 0.5 * h * blk_half[1])
    a31 = basis.op(-h * p1, -h * blk[1])
    a32 = basis.op(2.0 * h * p1, 2.0 * h * blk[1])
    b1 = basis.op(h * (p1 - 3 * p2 + 4 * p3), h * (blk[1] - 3 * blk[2] + 4 * blk[3]))
    b2 = basis.op(h * (4 * p2 - 8 * p3), h * (4 * blk[2] - 8 * blk[3]))
    b3 = basis.op(h * (4 * p3 - p2), h * (4 * blk[3] - blk[2]))
    w_maps = np.vstack([cw @ e_half, cw @ e_full]).T
    b_maps = np.vstack([(b1 @ bx).T, (b2 @ bx).T, (b3 @ bx).T])
    n_u = inputs.shape[0]
    d_stages = np.zeros((3, 2 * n_u, W_SIZE))
    d_stages[1, :n_u] = (cw @ a21 @ bx).T
    d_stages[2, :n_u] = (cw @ a31 @ bx).T
    d_stages[2, n_u:] = (cw @ a32 @ bx).T
    dofs = _dof_tuple(sensor_dofs)
    # One product per sensor, each the same as for that sensor alone (a matrix product of
    # all rows at once may round differently).
    acc_x = np.stack([model.a_matrix[n + dof, :] @ basis.t for dof in dofs])
    acc_u = np.stack([input_matrix(model)[n + dof, inputs] for dof in dofs])

    def c(x: np.ndarray) -> np.ndarray:
        return np.ascontiguousarray(x, dtype=float)

    return ModalStep(
        inputs=inputs,
        w_map=c(cw.T),
        w_maps=c(w_maps),
        db_maps=c((cw @ b_maps.T).T),
        d_stages=c(d_stages),
        e1r=c(p0.real),
        e1i=c(p0.imag),
        e0=c(blk[0]),
        b_maps=c(b_maps),
        acc_x=c(acc_x),
        acc_u=c(acc_u),
        t=c(basis.t),
        t_inv=c(basis.t_inv),
        y_maps=c(basis.t.T),
    )


def _dof_tuple(sensor_dofs: int | Sequence[int]) -> tuple[int, ...]:
    """The sensor DOFs as a tuple of ints (one DOF given alone, or several)."""
    if isinstance(sensor_dofs, int | np.integer):
        return (int(sensor_dofs),)
    return tuple(int(d) for d in sensor_dofs)


#: The modal steps built for each compiled model, by (step [s], sensor DOFs). A model does not
#: change once built (``CompiledModel``), so neither do its step matrices; an entry goes with
#: its model.
_STEPS: weakref.WeakKeyDictionary[CompiledModel, dict[tuple[float, tuple[int, ...]], ModalStep]] = (
    weakref.WeakKeyDictionary()
)


def cached_modal_step(
    model: CompiledModel, h: float, sensor_dofs: int | Sequence[int]
) -> ModalStep:
    """``modal_step(model, h, sensor_dofs)``, built once per model, step and sensors.

    The same arrays (hence the same bits) as a fresh ``modal_step``; the kernel only reads
    them. Kept while ``model`` lives (a weak reference): a second ``solve`` of one model skips
    the eigendecomposition and the phi functions.
    """
    steps = _STEPS.get(model)
    if steps is None:
        steps = {}
        _STEPS[model] = steps
    key = (float(h), _dof_tuple(sensor_dofs))
    step = steps.get(key)
    if step is None:
        step = modal_step(model, h, key[1])
        steps[key] = step
    return step


def modal_runner(
    model: CompiledModel,
    h: float,
    substeps: int,
    sensor_dofs: int | Sequence[int],
    limit: np.ndarray,
    record: bool,
    step: ModalStep | None = None,
) -> Callable[..., tuple[int, float]]:
    """``run(y, t0, count, acc, states)`` for ``solve``'s chunk loop, by modal ETDRK3.

    The modal state is kept between calls (``y`` receives the physical state after each
    call), and step k always runs from ``model.t_start_s + k h``: the result does not depend
    on the chunks.
    """
    if step is None:
        try:
            step = cached_modal_step(model, h, sensor_dofs)
        except ValueError as exc:
            raise ConfigError(
                f"solver.method: 'etdrk3' cannot be used for this model ({exc}); use 'etdrk2'"
            ) from None
    params = model.params()
    fs_step = 1.0 / (h * substeps)
    state: dict[str, np.ndarray] = {}

    def run(y: np.ndarray, t0: float, count: int, acc: np.ndarray, st: np.ndarray) -> tuple:
        if "x" not in state:
            state["x"] = step.t_inv @ y
            state["w"] = step.w_map.T @ state["x"]
        x = state["x"]
        k_first = round((t0 - model.t_start_s) * fs_step) * substeps
        result = run_etdrk3_modal(
            x, state["w"], model.t_start_s, k_first, h, substeps, count, step.inputs,
            step.w_maps, step.db_maps, step.d_stages, step.e1r, step.e1i, step.e0, step.b_maps,
            step.acc_x, step.acc_u, step.y_maps, params, acc, st, record and st.shape[0] > 0,
            limit,
        )  # fmt: skip
        y[:] = step.t @ x
        return result

    return run
