"""The packed arrays of a compiled model: the slots of every array the kernels read.

A compiled model reaches the numba kernels as one tuple of plain arrays, ``P`` (built by
:meth:`gearsim.model.arrays.CompiledModel.params`), whose slots are the ``P_*`` constants. Each
packed array has its own slot constants:

============  ==========================  ==================================================
prefix        array                       content
============  ==========================  ==================================================
``BI_*``      ``bear_i[b, :]`` int        DOF indices of bearing b (shaft station, pedestal),
                                          balls per row, rows in the contact sum
``BF_*``      ``bear_f[b, :]`` float      Hertz constant [N/m^1.5], clearance [m], cos of the
                                          contact angle, cage/shaft speed ratio, cage phase
                                          [rad], slip table scale, linearised stiffness [N/m]
``FI_*``      ``fault_i`` int             fault kind (``gearsim.model.fault_kinds``; 0
                                          healthy), bearing, the ball carrying the spall (-1:
                                          a race spall), depth profile
                                          (``gearsim.physics.spall.PROFILE_*``), tracks
``FF_*``      ``fault_f`` float           half width [m], ball radius [m], depth cap [m],
                                          profile parameter, the spall centre and its rate
                                          [rad, -], a ball spall's spin phase and ratio and
                                          track probability; after ``FF_SIZE`` its contact
                                          tracks (``TK_*``), then a wandering spin axis's
                                          per-pass draws
``RI_*``      ``rough_i`` int             rough race (``ROUGH_*``) and bearing
``RF_*``      ``rough_f`` float           profile origin [rad], shaft ratio
``MI_*``      ``mesh_i`` int              DOF indices of the gear pair
``MF_*``      ``mesh_f`` float            base radii [m], mean stiffness [N/m], damping
                                          [N s/m], teeth, TE amplitudes [m] and phases [rad],
                                          TE noise grid, unbalance [kg m] and phases [rad]
``AF_*``      ``ang_f`` float             start [s] and rate [1/s] of the shaft-angle table
``MT_*``      ``mesh_t`` float (scratch)  time terms of one instant (mesh stiffness, TE and
                                          its rate, unbalance forces, inertia)
``CT_*``      ``cage_t[b, :]`` (scratch)  cos and sin of the cage angle, slip-table knot
============  ==========================  ==================================================

This module is the one contract between the packing (``gearsim.model.compile``) and the
compiled force field (``gearsim.model.forces``) and time steppers (``gearsim.integrate``).
"""

from __future__ import annotations

import math

TWO_PI = 2.0 * math.pi

# Slots of the parameter tuple P.
P_F_CONST, P_F_ALPHA, P_BEAR_I, P_BEAR_F, P_BALL_CS, P_SLIP = 0, 1, 2, 3, 4, 5
P_FAULT_I, P_FAULT_F, P_ROUGH_I, P_ROUGH_F, P_ROUGH_PROFILE = 6, 7, 8, 9, 10
P_MESH_I, P_MESH_F, P_K_TABLE, P_TE_KNOTS, P_ANG_TAB, P_ANG_F = 11, 12, 13, 14, 15, 16

# Bearings: bear_i[b, :], bear_f[b, :].
BI_XS, BI_YS, BI_XP, BI_YP, BI_NBALLS, BI_NROWS = 0, 1, 2, 3, 4, 5
BF_KB, BF_CLEARANCE, BF_COS_ALPHA, BF_CAGE_RATIO, BF_CAGE_PHASE = 0, 1, 2, 3, 4
BF_SLIP_PER_RAD, BF_SLIP_THETA0, BF_KXX, BF_KXY, BF_KYX, BF_KYY = 5, 6, 7, 8, 9, 10
BF_SIZE = 11
# Localised fault (the kinds: gearsim.model.fault_kinds).
FI_KIND, FI_BEARING, FI_BALL, FI_PROFILE, FI_N_TRACKS = 0, 1, 2, 3, 4
FI_SIZE = 5
FF_HALF_WIDTH, FF_BALL_RADIUS, FF_DEPTH_CAP, FF_PROFILE_PARAMETER = 0, 1, 2, 3
FF_CENTRE, FF_CENTRE_RATE, FF_SPIN0, FF_SPIN_RATIO = 4, 5, 6, 7
FF_TRACK_PROBABILITY, FF_TRACK_PASS0 = 8, 9
FF_SIZE = 10
# Contact track t at fault_f[FF_SIZE + TK_SIZE * t + TK_*]: the phase
# TK_BALL_GAIN * psi_k + TK_SHAFT_GAIN * theta + TK_OFFSET read at wrap(phase - TK_SHIFT) *
# TK_ARC_RADIUS on a race of radius TK_RACE_RADIUS and curvature sign TK_SIGN.
TK_BALL_GAIN, TK_SHAFT_GAIN, TK_OFFSET, TK_SHIFT = 0, 1, 2, 3
TK_ARC_RADIUS, TK_RACE_RADIUS, TK_SIGN = 4, 5, 6
TK_SIZE = 7
TK_MAX = 2  # track slots in fault_f (a spall on a ball meets two races); unused ones zero
# A ball spall on a wandering spin axis: after the track slots, fault_f[FF_DRAWS + h -
# FF_TRACK_PASS0] is the uniform draw of the spall's half-revolution h (a race contact when
# below FF_TRACK_PROBABILITY).
FF_DRAWS = FF_SIZE + TK_MAX * TK_SIZE
# Rough race.
RI_RACE, RI_BEARING = 0, 1
RF_ORIGIN, RF_SHAFT_RATIO = 0, 1
ROUGH_NONE, ROUGH_OUTER, ROUGH_INNER = 0, 1, 2
# Gear mesh, transmission error and unbalance.
MI_THETA_P, MI_THETA_G, MI_Y_P, MI_Y_G, MI_X_P, MI_X_G = 0, 1, 2, 3, 4, 5
MF_RBP, MF_RBG, MF_K_MEAN, MF_C_M, MF_TEETH_OUT, MF_IN_RATIO = 0, 1, 2, 3, 4, 5
MF_RUNOUT, MF_RUNOUT_PHASE, MF_PROFILE, MF_PROFILE_PHASE = 6, 7, 8, 9
MF_NOISE_T0, MF_NOISE_RATE, MF_TABLE_CYCLES = 10, 11, 12
MF_UNB_IN, MF_UNB_IN_PHASE, MF_UNB_OUT, MF_UNB_OUT_PHASE, MF_TEETH_IN = 13, 14, 15, 16, 17
MF_SIZE = 18
# Output-shaft angle table: ang_tab[k] = (theta, omega, alpha) at t = t0 + k / rate.
AF_T0, AF_RATE = 0, 1
# Time terms shared by the stages at one instant: mesh_t[:].
MT_K, MT_E, MT_DE, MT_UPX, MT_UPY, MT_UGX, MT_UGY, MT_ALPHA = 0, 1, 2, 3, 4, 5, 6, 7
MT_SIZE = 8
# Cage terms of each bearing at one instant: cage_t[b, :] (cos and sin of the cage angle,
# knot and fraction of the slip table).
CT_COS, CT_SIN, CT_KNOT, CT_FRAC = 0, 1, 2, 3
CT_SIZE = 4

FAULT_NONE = 0  # fault_i[FI_KIND] of a healthy machine; the kinds' codes: fault_kinds
