"""The compiled force field of the 34-DOF model: f(q, v, t) on the packed arrays.

The model is written as y' = A y + [0, f(q, v, t) / m] with y = [q, v] (68 values): A holds
every linear element (structure, mean mesh stiffness, bearing contacts linearised about the
static equilibrium) and f the rest (Hertzian contacts minus their linearisation,
mesh-stiffness variation, transmission error, spalls, roughness, slip, unbalance, the inertia
of a varying speed, constant loads). This module computes f; the time steppers in
``gearsim.integrate.kernels`` advance y. The packed arrays and their slots are described in
``gearsim.model.layout``.

Speed: the steppers call these kernels with unpacked arrays inside their loops, so the rules
of ``gearsim.integrate.kernels`` hold here too: helpers are inlined (numba IR) and read their
array parameters before any branch, with one return, and nothing may raise (a call numba does
not inline, or a division under Python's error model, adds an error path that keeps the
reference counts of every argument). The loops over balls (directions, force sums) are kernels
of their own.

Determinism: no kernel here uses ``fastmath``. With reassociation, numba's freshly compiled
code and the code it loads from its disk cache summed the ball forces in other orders, and
the static equilibrium, hence every sample, differed in its last bits (about 1e-7 relative)
between a process's first run and later ones. Without it a seed gives the same bits whether
the kernels were compiled now or loaded.

Every angle is driven by the output shaft's angle theta_out(t), tabulated on a fixed time
grid (``ang_tab``: angle, speed, acceleration), so constant and varying speeds share one code
path and all positions are integrated from the speed.

The physics functions of ``gearsim.physics`` are compiled again here and inlined; numba's disk
cache of these kernels is keyed on the source of every module that contributes code to them
(``gearsim.model.kernel_cache``), so an edit to the physics always reaches the compiled code.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from gearsim.model import kernel_cache  # noqa: F401  (registers the cache locator first)
from gearsim.model.layout import (
    AF_RATE,
    AF_T0,
    BF_CAGE_PHASE,
    BF_CAGE_RATIO,
    BF_CLEARANCE,
    BF_COS_ALPHA,
    BF_KB,
    BF_KXX,
    BF_KXY,
    BF_KYX,
    BF_KYY,
    BF_SLIP_PER_RAD,
    BF_SLIP_THETA0,
    BI_NBALLS,
    BI_NROWS,
    BI_XP,
    BI_XS,
    BI_YP,
    BI_YS,
    CT_COS,
    CT_FRAC,
    CT_KNOT,
    CT_SIN,
    CT_SIZE,
    FAULT_NONE,
    FF_BALL_RADIUS,
    FF_CENTRE,
    FF_CENTRE_RATE,
    FF_DEPTH_CAP,
    FF_DRAWS,
    FF_HALF_WIDTH,
    FF_PROFILE_PARAMETER,
    FF_SIZE,
    FF_SPIN0,
    FF_SPIN_RATIO,
    FF_TRACK_PASS0,
    FF_TRACK_PROBABILITY,
    FI_BALL,
    FI_BEARING,
    FI_KIND,
    FI_N_TRACKS,
    FI_PROFILE,
    MF_C_M,
    MF_IN_RATIO,
    MF_K_MEAN,
    MF_NOISE_RATE,
    MF_NOISE_T0,
    MF_PROFILE,
    MF_PROFILE_PHASE,
    MF_RBG,
    MF_RBP,
    MF_RUNOUT,
    MF_RUNOUT_PHASE,
    MF_TABLE_CYCLES,
    MF_TEETH_IN,
    MF_TEETH_OUT,
    MF_UNB_IN,
    MF_UNB_IN_PHASE,
    MF_UNB_OUT,
    MF_UNB_OUT_PHASE,
    MI_THETA_G,
    MI_THETA_P,
    MI_X_G,
    MI_X_P,
    MI_Y_G,
    MI_Y_P,
    MT_ALPHA,
    MT_DE,
    MT_E,
    MT_K,
    MT_SIZE,
    MT_UGX,
    MT_UGY,
    MT_UPX,
    MT_UPY,
    P_ANG_F,
    P_ANG_TAB,
    P_BALL_CS,
    P_BEAR_F,
    P_BEAR_I,
    P_F_ALPHA,
    P_FAULT_F,
    P_FAULT_I,
    P_K_TABLE,
    P_MESH_F,
    P_MESH_I,
    P_ROUGH_F,
    P_ROUGH_I,
    P_ROUGH_PROFILE,
    P_SLIP,
    P_TE_KNOTS,
    RF_ORIGIN,
    RF_SHAFT_RATIO,
    RI_BEARING,
    RI_RACE,
    ROUGH_INNER,
    ROUGH_NONE,
    TK_ARC_RADIUS,
    TK_BALL_GAIN,
    TK_OFFSET,
    TK_RACE_RADIUS,
    TK_SHAFT_GAIN,
    TK_SHIFT,
    TK_SIGN,
    TK_SIZE,
    TWO_PI,
)
from gearsim.physics.hertz import hertz_contact_force_n
from gearsim.physics.roughness import roughness_depth_at
from gearsim.physics.spall import spall_loss_of_contact_m
from gearsim.physics.transmission_error import te_noise_rate_m_s, transmission_error_m

# The physics functions of the time loop, compiled again to be inlined (numba IR level)
# into the kernels below: a call that numba does not inline can raise, and its error path
# keeps the reference counts of the arrays live across it from being pruned (an atomic
# operation per array and use).
# With NUMBA_DISABLE_JIT=1 the decorated functions are plain Python (no ``py_func``).
_hertz = njit(inline="always")(getattr(hertz_contact_force_n, "py_func", hertz_contact_force_n))
_spall_loss = njit(inline="always")(
    getattr(spall_loss_of_contact_m, "py_func", spall_loss_of_contact_m)
)
_transmission_error = njit(inline="always")(
    getattr(transmission_error_m, "py_func", transmission_error_m)
)
_roughness_depth = njit(inline="always")(getattr(roughness_depth_at, "py_func", roughness_depth_at))


@njit(cache=True, inline="always")
def noise_rate(t: float, te_knots: np.ndarray, mesh_f: np.ndarray) -> float:
    """Rate of the random TE term [m/s] on the knot interval that holds ``t``, on the knot
    grid of ``mesh_f`` (``te_noise_rate_m_s``, Eq. 29 made step-independent)."""
    return te_noise_rate_m_s(t, te_knots, mesh_f[MF_NOISE_T0], mesh_f[MF_NOISE_RATE])


@njit(cache=True, inline="always")
def _wrap(angle: float) -> float:
    """Angle wrapped to [-pi, pi) [rad]."""
    return angle - TWO_PI * math.floor(angle / TWO_PI + 0.5)


@njit(cache=True, inline="always")
def _lerp_index(pos: float, n: int) -> tuple[int, float]:
    """Knot index and fraction of ``pos`` on a grid of ``n`` knots, clamped to its ends."""
    k = int(math.floor(pos))
    if k < 0:
        return 0, 0.0
    if k > n - 2:
        return n - 2, 1.0
    return k, pos - k


@njit(cache=True, inline="always")
def shaft_motion(t: float, ang_tab: np.ndarray, ang_f: np.ndarray) -> tuple[float, float, float]:
    """Output-shaft angle [rad], speed [rad/s] and acceleration [rad/s^2] at ``t``."""
    k, frac = _lerp_index((t - ang_f[AF_T0]) * ang_f[AF_RATE], ang_tab.shape[0])
    lo = ang_tab[k]
    hi = ang_tab[k + 1]
    # Angle: the exact integral of the linearly interpolated speed (so that d(theta)/dt =
    # omega holds between knots); speed linear; acceleration constant per interval.
    dt = 1.0 / ang_f[AF_RATE]
    s = frac * dt
    omega = lo[1] + (hi[1] - lo[1]) * frac
    theta = lo[0] + lo[1] * s + 0.5 * (hi[1] - lo[1]) / dt * s * s
    return theta, omega, (hi[1] - lo[1]) / dt


@njit(cache=True, inline="always")
def _track_loss(
    ball_gain: float,
    shaft_gain: float,
    offset: float,
    shift: float,
    arc_radius: float,
    race_radius: float,
    sign: float,
    ball_angle: float,
    theta_out: float,
    half: float,
    r_ball: float,
    cap: float,
    profile: int,
    parameter: float,
) -> float:
    """Contact loss on one contact track (``TK_*`` slots, read by the caller) [m]."""
    phase = ball_gain * ball_angle + offset + shaft_gain * theta_out
    arc = _wrap(phase - shift) * arc_radius
    return _spall_loss(arc, half, r_ball, race_radius, sign, cap, profile, parameter)


@njit(cache=True, inline="always")
def pass_meets_race(theta_out: float, fault_f: np.ndarray) -> float:
    """1 where the spall's current pass meets a race, else 0 (always 1 on a fixed track).

    A ball spall on a wandering spin axis meets a race on a random share of its passes: the
    draw of the nearest pass (half revolution h of the spin; outer at even h, inner at odd h).
    A spall far narrower than a half turn meets one race at a time, so one draw decides.
    Evaluated once per instant, for every ball.
    """
    spin = fault_f[FF_SPIN0] + fault_f[FF_SPIN_RATIO] * theta_out
    track = fault_f[FF_TRACK_PROBABILITY]
    idx = FF_DRAWS + int(math.floor(spin / math.pi + 0.5) - fault_f[FF_TRACK_PASS0])
    idx = min(max(idx, FF_DRAWS), fault_f.shape[0] - 1)
    draw = fault_f[idx]
    return 1.0 if track >= 1.0 or draw < track else 0.0


@njit(cache=True, inline="always")
def _contact_loss(
    k: int,
    ball_angle: float,
    theta_out: float,
    meets: float,
    fault_i: np.ndarray,
    fault_f: np.ndarray,
) -> float:
    """Contact loss of ball ``k`` [m] given :func:`pass_meets_race` at this instant."""
    # Parameters first, branches after, one return: inlined into the time loop, an array
    # read only on some paths keeps its reference count from being pruned (an atomic
    # operation per use). So both track slots are read here; the second is evaluated only
    # for a fault that has it.
    profile = fault_i[FI_PROFILE]
    ball = fault_i[FI_BALL]
    n_tracks = fault_i[FI_N_TRACKS]
    parameter = fault_f[FF_PROFILE_PARAMETER]
    half = fault_f[FF_HALF_WIDTH]
    r_ball = fault_f[FF_BALL_RADIUS]
    cap = fault_f[FF_DEPTH_CAP]
    o = FF_SIZE
    a1, b1, c1, d1 = (
        fault_f[o + TK_BALL_GAIN],
        fault_f[o + TK_SHAFT_GAIN],
        fault_f[o + TK_OFFSET],
        fault_f[o + TK_SHIFT],
    )
    rho1, race1, sign1 = (
        fault_f[o + TK_ARC_RADIUS],
        fault_f[o + TK_RACE_RADIUS],
        fault_f[o + TK_SIGN],
    )
    o = FF_SIZE + TK_SIZE
    a2, b2, c2, d2 = (
        fault_f[o + TK_BALL_GAIN],
        fault_f[o + TK_SHAFT_GAIN],
        fault_f[o + TK_OFFSET],
        fault_f[o + TK_SHIFT],
    )
    rho2, race2, sign2 = (
        fault_f[o + TK_ARC_RADIUS],
        fault_f[o + TK_RACE_RADIUS],
        fault_f[o + TK_SIGN],
    )
    depth = 0.0
    if n_tracks > 0 and (ball < 0 or k == ball):
        depth = _track_loss(
            a1, b1, c1, d1, rho1, race1, sign1, ball_angle, theta_out, half, r_ball, cap,
            profile, parameter,
        )  # fmt: skip
        if n_tracks > 1:
            depth += _track_loss(
                a2, b2, c2, d2, rho2, race2, sign2, ball_angle, theta_out, half, r_ball, cap,
                profile, parameter,
            )  # fmt: skip
        depth *= meets
    return depth


@njit(cache=True, inline="always")
def ball_fault_depth(
    k: int, ball_angle: float, theta_out: float, fault_i: np.ndarray, fault_f: np.ndarray
) -> float:
    """Contact loss of ball ``k`` of the faulty row [m] (Eqs. 16, 19 along the ball's path).

    The sum over the fault's contact tracks (:mod:`gearsim.model.fault_kinds`) of the spall
    profile at each track's arc position; zero on a ball that does not carry a ball spall,
    and on a pass that a wandering spin axis takes off the races.
    """
    meets = pass_meets_race(theta_out, fault_f)
    return _contact_loss(k, ball_angle, theta_out, meets, fault_i, fault_f)


@njit(cache=True, inline="always")
def _balls_near_spall(
    cage: float, theta_out: float, n_balls: int, fault_i: np.ndarray, fault_f: np.ndarray
) -> tuple[int, int]:
    """Range (first, count) of ball indices (mod n) that can touch the spall now.

    A race spall is narrower than the ball pitch, so only the ball nominally nearest to its
    centre and its two neighbours (for slip) are checked; a ball spall concerns one ball;
    without a fault the range is empty.
    """
    ball = fault_i[FI_BALL]
    n_tracks = fault_i[FI_N_TRACKS]
    centre = fault_f[FF_CENTRE] + fault_f[FF_CENTRE_RATE] * theta_out
    first = ball
    count = 1
    if ball < 0:
        pitch = TWO_PI / n_balls
        nearest = int(math.floor((centre - cage) / pitch + 0.5))
        first = (nearest - 1) % n_balls
        count = 3
    if n_tracks == 0:
        count = 0
    return first, count


@njit(cache=True, inline="always")
def _ball_directions(
    ball_c: np.ndarray,
    ball_s: np.ndarray,
    row: int,
    b: int,
    n_balls: int,
    c_cage: float,
    s_cage: float,
    ball_cs: np.ndarray,
    slip: np.ndarray,
    knot: int,
    frac: float,
) -> None:
    """cos and sin of every ball angle of bearing ``b`` (branch-free, vectorised).

    The angle is cage + 2 pi j / n + psi_j: a rotation of the cage's cosine and sine, and a
    fifth-order series in the small slip offset psi (|psi| < 0.1 rad: error below 1e-9).
    """
    for j in range(n_balls):
        lo = slip[b, knot, j]
        psi = lo + (slip[b, knot + 1, j] - lo) * frac
        p2 = psi * psi
        c_psi = 1.0 - p2 * (0.5 - p2 * (1.0 / 24.0))
        s_psi = psi * (1.0 - p2 * (1.0 / 6.0 - p2 * (1.0 / 120.0)))
        c0 = c_cage * ball_cs[b, 0, j] - s_cage * ball_cs[b, 1, j]
        s0 = s_cage * ball_cs[b, 0, j] + c_cage * ball_cs[b, 1, j]
        ball_c[row, j] = c0 * c_psi - s0 * s_psi
        ball_s[row, j] = s0 * c_psi + c0 * s_psi


@njit(cache=True)
def _all_ball_directions(
    ball_c: np.ndarray,
    ball_s: np.ndarray,
    row0: int,
    cage_t: np.ndarray,
    bear_i: np.ndarray,
    ball_cs: np.ndarray,
    slip: np.ndarray,
) -> None:
    """cos and sin of every ball angle of every bearing, from the cage terms ``cage_t``
    written by ``_time_terms``, into rows ``row0 + b`` (a kernel of its own)."""
    for b in range(bear_i.shape[0]):
        _ball_directions(
            ball_c,
            ball_s,
            row0 + b,
            b,
            bear_i[b, BI_NBALLS],
            cage_t[b, CT_COS],
            cage_t[b, CT_SIN],
            ball_cs,
            slip,
            int(cage_t[b, CT_KNOT]),
            cage_t[b, CT_FRAC],
        )


@njit(cache=True, inline="always")
def _unbalance_force(
    me: float, angle: float, omega: float, alpha: float, sign: float
) -> tuple[float, float]:
    """Force of an unbalance m e at ``angle`` on a shaft turning at ``sign`` x ``omega`` [N]:
    m e omega^2 outward plus m e alpha against the angular acceleration ``sign`` x ``alpha``
    (the mass's inertia, -m times its acceleration)."""
    return unbalance_force_cs(me, math.cos(angle), math.sin(angle), omega, alpha, sign)


@njit(cache=True, inline="always")
def mesh_stiffness_at(theta: float, mesh_f: np.ndarray, k_table: np.ndarray) -> float:
    """Mesh stiffness [N/m] at output-shaft angle ``theta`` [rad]: the table over one or
    several mesh cycles (``MF_TABLE_CYCLES``), linearly interpolated and periodic.

    The one copy of the look-up, for the 34-DOF force field and the reduced one alike.
    """
    cycles = mesh_f[MF_TEETH_OUT] * theta / TWO_PI / mesh_f[MF_TABLE_CYCLES]
    n_tab = k_table.shape[0]
    pos = (cycles - math.floor(cycles)) * n_tab
    idx = int(pos)
    if idx >= n_tab:
        idx = n_tab - 1
    frac = pos - idx
    nxt = idx + 1 if idx + 1 < n_tab else 0
    return k_table[idx] + (k_table[nxt] - k_table[idx]) * frac


@njit(cache=True, inline="always")
def unbalance_force_cs(
    me: float, c: float, s: float, omega: float, alpha: float, sign: float
) -> tuple[float, float]:
    """:func:`_unbalance_force` from the cosine ``c`` and sine ``s`` of the unbalance's angle.

    The one copy of the formula, for the 34-DOF force field and the reduced one
    (``gearsim.model.reduced_forces``, which takes its sines from a table) alike.
    """
    return me * (omega * omega * c + sign * alpha * s), me * (omega * omega * s - sign * alpha * c)


@njit(cache=True, inline="always")
def _ball_angle(
    b: int, j: int, theta: float, bear_i: np.ndarray, bear_f: np.ndarray, slip: np.ndarray
) -> tuple[float, float]:
    """Angle of ball j of bearing b [rad], with its slip offset, and the cage angle [rad]."""
    cage = bear_f[b, BF_CAGE_PHASE] + bear_f[b, BF_CAGE_RATIO] * theta
    pos = (theta - bear_f[b, BF_SLIP_THETA0]) * bear_f[b, BF_SLIP_PER_RAD]
    knot, frac = _lerp_index(pos, slip.shape[1])
    lo = slip[b, knot, j]
    psi = lo + (slip[b, knot + 1, j] - lo) * frac
    return cage + TWO_PI * j / bear_i[b, BI_NBALLS] + psi, cage


@njit(cache=True, inline="always")
def _spall_depths(
    theta: float,
    depth: np.ndarray,
    bear_i: np.ndarray,
    bear_f: np.ndarray,
    slip: np.ndarray,
    fault_i: np.ndarray,
    fault_f: np.ndarray,
) -> None:
    """Contact loss of each ball of the faulty row [m]; zero for the balls off the spall (all
    of them without a fault)."""
    b = fault_i[FI_BEARING]
    n_balls = bear_i[b, BI_NBALLS]
    for j in range(depth.shape[0]):
        depth[j] = 0.0
    cage = bear_f[b, BF_CAGE_PHASE] + bear_f[b, BF_CAGE_RATIO] * theta
    first, count = _balls_near_spall(cage, theta, n_balls, fault_i, fault_f)
    meets = pass_meets_race(theta, fault_f)
    for jj in range(first, first + count):
        j = jj % n_balls
        angle, _ = _ball_angle(b, j, theta, bear_i, bear_f, slip)
        depth[j] = _contact_loss(j, angle, theta, meets, fault_i, fault_f)


@njit(cache=True, inline="always")
def _rough_depths(
    theta: float,
    rough: np.ndarray,
    bear_i: np.ndarray,
    bear_f: np.ndarray,
    slip: np.ndarray,
    rough_i: np.ndarray,
    rough_f: np.ndarray,
    profile: np.ndarray,
) -> None:
    """Roughness depth under each ball of the rough bearing [m] (nothing without roughness)."""
    b = rough_i[RI_BEARING]
    race = rough_i[RI_RACE]
    origin = rough_f[RF_ORIGIN]
    shaft_ratio = rough_f[RF_SHAFT_RATIO]
    if race == ROUGH_INNER:
        origin += shaft_ratio * theta
    n_balls = bear_i[b, BI_NBALLS] if race != ROUGH_NONE else 0
    for j in range(n_balls):
        angle, _ = _ball_angle(b, j, theta, bear_i, bear_f, slip)
        rough[j] = _roughness_depth(profile, angle - origin)


@njit(cache=True, inline="always")
def time_terms(
    t: float,
    ball_c: np.ndarray,
    ball_s: np.ndarray,
    depth: np.ndarray,
    rough: np.ndarray,
    mesh_t: np.ndarray,
    P: tuple,
) -> None:
    """Everything that depends on time alone, at ``t``.

    Writes ``ball_c``/``ball_s`` (4, n_max): cosine and sine of every ball's angle (cage +
    2 pi j / n + slip offset); ``depth`` (n_max,): spall contact loss of the faulty row's
    balls [m]; ``rough`` (n_max,): roughness depth under each ball of the rough bearing [m];
    ``mesh_t`` (MT_SIZE,): mesh stiffness [N/m], transmission error [m] and its rate [m/s],
    unbalance forces on pinion and gear [N], output-shaft acceleration [rad/s^2]. Computed
    once per time point and shared by every stage evaluated at that time.
    """
    cage_t = np.empty((P[P_BEAR_I].shape[0], CT_SIZE))
    _time_terms(
        t,
        cage_t,
        depth,
        rough,
        mesh_t,
        P[P_BEAR_I],
        P[P_BEAR_F],
        P[P_SLIP],
        P[P_FAULT_I],
        P[P_FAULT_F],
        P[P_ROUGH_I],
        P[P_ROUGH_F],
        P[P_ROUGH_PROFILE],
        P[P_MESH_F],
        P[P_K_TABLE],
        P[P_TE_KNOTS],
        P[P_ANG_TAB],
        P[P_ANG_F],
    )
    _all_ball_directions(ball_c, ball_s, 0, cage_t, P[P_BEAR_I], P[P_BALL_CS], P[P_SLIP])


@njit(cache=True, error_model="numpy")
def _time_terms(
    t: float,
    cage_t: np.ndarray,
    depth: np.ndarray,
    rough: np.ndarray,
    mesh_t: np.ndarray,
    bear_i: np.ndarray,
    bear_f: np.ndarray,
    slip: np.ndarray,
    fault_i: np.ndarray,
    fault_f: np.ndarray,
    rough_i: np.ndarray,
    rough_f: np.ndarray,
    rough_profile: np.ndarray,
    mesh_f: np.ndarray,
    k_table: np.ndarray,
    te_knots: np.ndarray,
    ang_tab: np.ndarray,
    ang_f: np.ndarray,
) -> None:
    """``time_terms`` on the unpacked parameter arrays, but for the ball directions: the cage
    terms go to ``cage_t`` for ``_all_ball_directions``.

    Every helper is inlined and nothing can raise (``error_model="numpy"``: the divisions
    by ball counts and table rates, never zero, would give inf instead of raising), so that
    the reference counts of the arguments are pruned away.
    """
    theta, omega, alpha = shaft_motion(t, ang_tab, ang_f)

    n_knots = slip.shape[1]
    for b in range(bear_i.shape[0]):
        cage = bear_f[b, BF_CAGE_PHASE] + bear_f[b, BF_CAGE_RATIO] * theta
        pos = (theta - bear_f[b, BF_SLIP_THETA0]) * bear_f[b, BF_SLIP_PER_RAD]
        knot, frac = _lerp_index(pos, n_knots)
        cage_t[b, CT_COS] = math.cos(cage)
        cage_t[b, CT_SIN] = math.sin(cage)
        cage_t[b, CT_KNOT] = knot
        cage_t[b, CT_FRAC] = frac
    # The faulty and the rough bearing, apart, so that the healthy loop stays lean (both
    # do nothing without a fault or roughness).
    _spall_depths(theta, depth, bear_i, bear_f, slip, fault_i, fault_f)
    _rough_depths(theta, rough, bear_i, bear_f, slip, rough_i, rough_f, rough_profile)

    # Mesh stiffness by mesh cycle (a table over one or several cycles, e.g. a faulty tooth's
    # revolution), transmission error by the shaft angles (Eqs. 27-29).
    mesh_t[MT_K] = mesh_stiffness_at(theta, mesh_f, k_table)
    ratio = mesh_f[MF_IN_RATIO]
    theta_in = ratio * theta
    omega_in = ratio * omega
    e, de = _transmission_error(
        t,
        theta_in,
        omega_in,
        int(mesh_f[MF_TEETH_IN]),
        mesh_f[MF_RUNOUT],
        mesh_f[MF_RUNOUT_PHASE],
        mesh_f[MF_PROFILE],
        mesh_f[MF_PROFILE_PHASE],
        te_knots,
        mesh_f[MF_NOISE_T0],
        mesh_f[MF_NOISE_RATE],
    )
    mesh_t[MT_E] = e
    mesh_t[MT_DE] = de
    # Unbalance m e (w^2 radial + alpha tangential), turning with each shaft; the output
    # shaft turns the other way (angle -theta).
    unb_in = mesh_f[MF_UNB_IN]
    unb_in_phase = mesh_f[MF_UNB_IN_PHASE]
    unb_out = mesh_f[MF_UNB_OUT]
    unb_out_phase = mesh_f[MF_UNB_OUT_PHASE]
    mesh_t[MT_UPX] = 0.0
    mesh_t[MT_UPY] = 0.0
    mesh_t[MT_UGX] = 0.0
    mesh_t[MT_UGY] = 0.0
    if unb_in != 0.0:
        fx, fy = _unbalance_force(unb_in, theta_in + unb_in_phase, omega_in, ratio * alpha, 1.0)
        mesh_t[MT_UPX] = fx
        mesh_t[MT_UPY] = fy
    if unb_out != 0.0:
        fx, fy = _unbalance_force(unb_out, -theta + unb_out_phase, omega, alpha, -1.0)
        mesh_t[MT_UGX] = fx
        mesh_t[MT_UGY] = fy
    mesh_t[MT_ALPHA] = alpha


@njit(cache=True, inline="always")
def _ball_force_sum(
    dx: float,
    dy: float,
    ball_c: np.ndarray,
    ball_s: np.ndarray,
    b: int,
    n_balls: int,
    kb: float,
    clearance: float,
    cos_a: float,
    n_rows: float,
) -> tuple[float, float]:
    """Sum of the healthy ball forces of bearing ``b`` (directions in row ``b`` of
    ``ball_c``, ``ball_s``) on its pedestal, (f_x, f_y) [N].

    Branch-free so that it vectorises; delta_j = (dx cos phi_j + dy sin phi_j) cos alpha - c,
    f_j = k_b max(delta_j, 0)^1.5 (Eqs. 6-7, 13).
    """
    fx = 0.0
    fy = 0.0
    scale = kb * n_rows * cos_a
    for j in range(n_balls):
        c_j = ball_c[b, j]
        s_j = ball_s[b, j]
        delta = max((dx * c_j + dy * s_j) * cos_a - clearance, 0.0)
        force = scale * delta * math.sqrt(delta)
        fx += force * c_j
        fy += force * s_j
    return fx, fy


@njit(cache=True)
def _healthy_ball_forces(
    y: np.ndarray, ball_c: np.ndarray, ball_s: np.ndarray, row0: int, bear_i: np.ndarray,
    bear_f: np.ndarray, sums: np.ndarray,
) -> None:  # fmt: skip
    """``sums[b] = _ball_force_sum(...)`` for every bearing at state ``y``, ball directions in
    rows ``row0 + b`` (a kernel of its own)."""
    for b in range(bear_i.shape[0]):
        dx = y[bear_i[b, BI_XS]] - y[bear_i[b, BI_XP]]
        dy = y[bear_i[b, BI_YS]] - y[bear_i[b, BI_YP]]
        fx, fy = _ball_force_sum(
            dx,
            dy,
            ball_c,
            ball_s,
            row0 + b,
            bear_i[b, BI_NBALLS],
            bear_f[b, BF_KB],
            bear_f[b, BF_CLEARANCE],
            bear_f[b, BF_COS_ALPHA],
            float(bear_i[b, BI_NROWS]),
        )
        sums[b, 0] = fx
        sums[b, 1] = fy


@njit(cache=True, inline="always")
def _faulty_row_forces(
    fx: float,
    fy: float,
    dx: float,
    dy: float,
    ball_c: np.ndarray,
    ball_s: np.ndarray,
    row: int,
    n_balls: int,
    depth: np.ndarray,
    rough: np.ndarray,
    rough_here: bool,
    kb: float,
    clearance: float,
    cos_a: float,
) -> tuple[float, float]:
    """(fx, fy) with the faulty row's contact force replaced by the one with the spall.

    For each ball over the spall (``depth[j] > 0``, the loss of contact beta_j C_d of
    Eqs. 16, 19 [m]) the healthy row force k_b delta^1.5 already in (fx, fy) is exchanged for
    k_b (delta - beta_j C_d)^1.5 (Eq. 13), along the ball's direction in row ``row`` of
    ``ball_c``, ``ball_s``; a rough race (``rough_here``) lowers delta by ``rough[j]`` first.
    The one copy of this contact, for the 34-DOF force field and the reduced one
    (``gearsim.model.reduced_forces``) alike.
    """
    for j in range(n_balls):
        if depth[j] > 0.0:
            c_j = ball_c[row, j]
            s_j = ball_s[row, j]
            delta = (dx * c_j + dy * s_j) * cos_a - clearance
            if rough_here:
                delta -= rough[j]
            extra = _hertz(delta - depth[j], kb, 1.5)
            extra -= _hertz(delta, kb, 1.5)
            fx += extra * cos_a * c_j
            fy += extra * cos_a * s_j
    return fx, fy


@njit(cache=True, inline="always")
def state_forces(
    y: np.ndarray,
    f: np.ndarray,
    ball_c: np.ndarray,
    ball_s: np.ndarray,
    depth: np.ndarray,
    rough: np.ndarray,
    mesh_t: np.ndarray,
    f_const: np.ndarray,
    P: tuple,
    subtract_linear: bool,
) -> None:
    """Forces on every DOF at state ``y`` given the time terms, written into ``f``.

    With ``subtract_linear`` the linear parts held by A (bearing contacts linearised about
    equilibrium, mean mesh stiffness, mesh damping) are left out; without it the forces are
    the full physical ones (used for the static equilibrium). ``f_const`` is added.
    """
    sums = np.empty((P[P_BEAR_I].shape[0], 2))
    _healthy_ball_forces(y, ball_c, ball_s, 0, P[P_BEAR_I], P[P_BEAR_F], sums)
    _state_forces(
        y,
        f,
        sums,
        ball_c,
        ball_s,
        0,
        depth,
        rough,
        mesh_t,
        f_const,
        P[P_F_ALPHA],
        P[P_BEAR_I],
        P[P_BEAR_F],
        P[P_FAULT_I],
        P[P_ROUGH_I],
        P[P_MESH_I],
        P[P_MESH_F],
        subtract_linear,
    )


@njit(cache=True, error_model="numpy")
def _state_forces(
    y: np.ndarray,
    f: np.ndarray,
    sums: np.ndarray,
    ball_c: np.ndarray,
    ball_s: np.ndarray,
    row0: int,
    depth: np.ndarray,
    rough: np.ndarray,
    mesh_t: np.ndarray,
    f_const: np.ndarray,
    f_alpha: np.ndarray,
    bear_i: np.ndarray,
    bear_f: np.ndarray,
    fault_i: np.ndarray,
    rough_i: np.ndarray,
    mesh_i: np.ndarray,
    mesh_f: np.ndarray,
    subtract_linear: bool,
) -> None:
    """``state_forces`` on the unpacked parameter arrays, with the healthy ball-force sums
    ``sums`` of ``_healthy_ball_forces`` and the ball directions in rows ``row0 + b`` of
    ``ball_c``, ``ball_s`` (every helper inlined, nothing that can raise: the
    reference counts of the arguments are pruned away)."""
    n = f.shape[0]
    alpha = mesh_t[MT_ALPHA]
    for i in range(n):
        f[i] = f_const[i] + f_alpha[i] * alpha
    for b in range(bear_i.shape[0]):
        xs = bear_i[b, BI_XS]
        ys = bear_i[b, BI_YS]
        xp = bear_i[b, BI_XP]
        yp = bear_i[b, BI_YP]
        n_balls = bear_i[b, BI_NBALLS]
        n_rows = bear_i[b, BI_NROWS]
        kb = bear_f[b, BF_KB]
        clearance = bear_f[b, BF_CLEARANCE]
        cos_a = bear_f[b, BF_COS_ALPHA]
        dx = y[xs] - y[xp]
        dy = y[ys] - y[yp]
        rough_here = rough_i[RI_RACE] != ROUGH_NONE and rough_i[RI_BEARING] == b
        if rough_here:
            fx = 0.0
            fy = 0.0
            for j in range(n_balls):
                c_j = ball_c[row0 + b, j]
                s_j = ball_s[row0 + b, j]
                delta = (dx * c_j + dy * s_j) * cos_a - clearance - rough[j]
                force = _hertz(delta, kb, 1.5) * n_rows * cos_a
                fx += force * c_j
                fy += force * s_j
        else:
            fx = sums[b, 0]
            fy = sums[b, 1]
        if fault_i[FI_KIND] != FAULT_NONE and fault_i[FI_BEARING] == b:
            fx, fy = _faulty_row_forces(
                fx, fy, dx, dy, ball_c, ball_s, row0 + b, n_balls, depth, rough, rough_here,
                kb, clearance, cos_a,
            )  # fmt: skip
        if subtract_linear:
            fx -= bear_f[b, BF_KXX] * dx + bear_f[b, BF_KXY] * dy
            fy -= bear_f[b, BF_KYX] * dx + bear_f[b, BF_KYY] * dy
        f[xs] -= fx
        f[ys] -= fy
        f[xp] += fx
        f[yp] += fy

    ip = mesh_i[MI_THETA_P]
    ig = mesh_i[MI_THETA_G]
    jp = mesh_i[MI_Y_P]
    jg = mesh_i[MI_Y_G]
    r_bp = mesh_f[MF_RBP]
    r_bg = mesh_f[MF_RBG]
    k_m = mesh_t[MT_K]
    delta = r_bp * y[ip] - r_bg * y[ig] - y[jp] + y[jg]
    force = k_m * mesh_t[MT_E] + mesh_f[MF_C_M] * mesh_t[MT_DE]
    if subtract_linear:
        force += (k_m - mesh_f[MF_K_MEAN]) * delta
    else:
        ddelta = r_bp * y[n + ip] - r_bg * y[n + ig] - y[n + jp] + y[n + jg]
        force += k_m * delta + mesh_f[MF_C_M] * ddelta
    f[ip] -= r_bp * force
    f[ig] += r_bg * force
    f[jp] += force
    f[jg] -= force
    f[mesh_i[MI_X_P]] += mesh_t[MT_UPX]
    f[jp] += mesh_t[MT_UPY]
    f[mesh_i[MI_X_G]] += mesh_t[MT_UGX]
    f[jg] += mesh_t[MT_UGY]


@njit(cache=True, inline="always")
def time_term_buffers(P: tuple) -> tuple:
    """Empty arrays for :func:`time_terms`: the ball directions (cosines, sines; bearings x
    balls), the spall and roughness depths per ball [m] (zero: no ball over a fault), and the
    mesh terms."""
    n_bear = P[P_BEAR_I].shape[0]
    n_max = P[P_BALL_CS].shape[2]
    return (
        np.empty((n_bear, n_max)),
        np.empty((n_bear, n_max)),
        np.zeros(n_max),
        np.zeros(n_max),
        np.empty(MT_SIZE),
    )


@njit(cache=True)
def nonlinear_force(
    y: np.ndarray, t: float, f: np.ndarray, f_const: np.ndarray, P: tuple, subtract_linear: bool
) -> None:
    """f(q, v, t): the forces not in A (or, without ``subtract_linear``, all forces)."""
    ball_c, ball_s, depth, rough, mesh_t = time_term_buffers(P)
    time_terms(t, ball_c, ball_s, depth, rough, mesh_t, P)
    state_forces(y, f, ball_c, ball_s, depth, rough, mesh_t, f_const, P, subtract_linear)
