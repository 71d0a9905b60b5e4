"""CompiledModel: the arrays of one simulation, the contract between the model and the kernels."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from gearsim.config.models import SimulationConfig
from gearsim.model.assembly import LinearStructure
from gearsim.model.dofs import DofMap

__all__ = ["CompiledModel"]


@dataclass(frozen=True, eq=False)
class CompiledModel:
    """The arrays of one simulation, ready for the kernels (immutable once built).

    Built in stages by :func:`gearsim.model.compile.compile_model`: the arrays of the
    configuration (:func:`~gearsim.model.compile.assemble_arrays`, with ``y0`` and
    ``a_matrix`` still None), then the static equilibrium, the fault placed in the load zone
    and the linearisation, each stage a new object (``dataclasses.replace``).

    Attributes
    ----------
    config : SimulationConfig
    dofs : DofMap
    structure : LinearStructure
    t_start_s : float
        Start of the integration (the settling interval precedes t = 0) [s].
    n_settle : int
        Output-sample periods simulated before t = 0 [-].
    inv_mass : ndarray (34,)
        Inverse mass or inertia of each DOF [1/kg, 1/(kg m^2)].
    f_const : ndarray (34,)
        Constant forces and torques: gravity, drive and load torque [N, N m].
    f_alpha : ndarray (34,)
        Torque per unit output-shaft acceleration (varying speed) [N m s^2/rad].
    bear_i, bear_f : ndarray (n_bearings, 6) int, (n_bearings, 11) float
        Bearings: DOF indices, balls and rows; Hertz constant, clearance, cage ratio,
        slip-table scale, linearised stiffness (slots ``BI_*``, ``BF_*``).
    ball_cs : ndarray (n_bearings, 2, n_balls)
        cos and sin of each ball's nominal place in its cage [-].
    slip : ndarray (n_bearings, n_knots, n_balls)
        Random slip of each ball, one knot per ball pass [rad].
    fault_i, fault_f : ndarray (4,) int, (10,) float
        The localised fault (slots ``FI_*``, ``FF_*``); zeros without one.
    rough_i, rough_f, rough_profile : ndarray (2,) int, (2,) float, (n,) float
        The rough race (slots ``RI_*``, ``RF_*``) and its depth profile [m].
    mesh_i, mesh_f : ndarray (6,) int, (18,) float
        Gear DOF indices; mesh, TE and unbalance parameters (slots ``MI_*``, ``MF_*``).
    k_table : ndarray (n,)
        Mesh stiffness over ``MF_TABLE_CYCLES`` mesh periods, uniform in phase [N/m].
    te_knots : ndarray (n,)
        Random transmission error at its knots [m].
    ang_tab, ang_f : ndarray (n, 3), (2,)
        Output-shaft angle, speed and acceleration at t = t0 + k / rate [rad, rad/s,
        rad/s^2]; (t0 [s], rate [1/s]).
    load_zone_rad : ndarray (4,)
        Direction of the static load of each bearing on its outer race [rad].
    y0 : ndarray (68,) or None
        Initial state, the static equilibrium at ``t_start_s`` [m, rad, m/s, rad/s].
    a_matrix : ndarray (68, 68) or None
        State matrix of the system linearised about ``y0``.

    The layout of the packed arrays is documented in :mod:`gearsim.model.layout`.
    """

    config: SimulationConfig
    dofs: DofMap
    structure: LinearStructure
    t_start_s: float
    n_settle: int
    inv_mass: np.ndarray
    f_const: np.ndarray
    f_alpha: np.ndarray
    bear_i: np.ndarray
    bear_f: np.ndarray
    ball_cs: np.ndarray
    slip: np.ndarray
    fault_i: np.ndarray
    fault_f: np.ndarray
    rough_i: np.ndarray
    rough_f: np.ndarray
    rough_profile: np.ndarray
    mesh_i: np.ndarray
    mesh_f: np.ndarray
    k_table: np.ndarray
    te_knots: np.ndarray
    ang_tab: np.ndarray
    ang_f: np.ndarray
    load_zone_rad: np.ndarray = field(default_factory=lambda: np.zeros(4))
    y0: np.ndarray | None = None
    a_matrix: np.ndarray | None = None

    @property
    def is_ready(self) -> bool:
        """Whether the equilibrium and the linearisation are in (the model can be integrated)."""
        return self.y0 is not None and self.a_matrix is not None

    def output_shaft_angle_rad(self, n_samples: int) -> np.ndarray:
        """Output-shaft angle at the first ``n_samples`` output samples (t = k / fs) [rad]."""
        return self.ang_tab[self.n_settle : self.n_settle + n_samples, 0].copy()

    def params(self) -> tuple[np.ndarray, ...]:
        """The parameter tuple P of the kernels (slots ``gearsim.model.layout.P_*``)."""
        return (
            self.f_const,
            self.f_alpha,
            self.bear_i,
            self.bear_f,
            self.ball_cs,
            self.slip,
            self.fault_i,
            self.fault_f,
            self.rough_i,
            self.rough_f,
            self.rough_profile,
            self.mesh_i,
            self.mesh_f,
            self.k_table,
            self.te_knots,
            self.ang_tab,
            self.ang_f,
        )
