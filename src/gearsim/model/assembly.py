"""Assembly of the linear structure: masses, springs and dampers of a machine's model.

Every linear element is a spring-damper along a generalised direction g (a vector over the
DOF): it adds k g g^T to K and c g g^T to C. A two-DOF element between i and j has
g = e_i - e_j; an element to ground has g = e_i. The gear mesh is the element along
g = r_bp e_theta_pinion - r_bg e_theta_gear - e_y_pinion + e_y_gear, so that its compression
is delta = g . q (+ the transmission error). The Hertzian bearing contacts are nonlinear and
are added by the kernel; their linearisation about the static equilibrium is added here only
for the modal analysis and the exponential integrator.

References
----------
.. [1] N. Sawalhi, R.B. Randall (2008), Tables 1-2, Eqs. 8-12, 30-34.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from gearsim.config.models import SimulationConfig
from gearsim.model.dofs import DofMap, machine_dof_map

__all__ = ["LinearStructure", "assemble_structure", "base_radii_m", "linear_stiffness"]


@dataclass(frozen=True)
class LinearStructure:
    """Linear part of the model.

    Attributes
    ----------
    dofs : DofMap
    mass : ndarray, shape (n,)
        Diagonal of the mass matrix [kg or kg m^2].
    stiffness : ndarray, shape (n, n)
        Structural stiffness K without the bearing contacts and the gear mesh [N/m, N m/rad].
    damping : ndarray, shape (n, n)
        Damping C including the mesh and bearing dampers [N s/m, N m s/rad].
    mesh_direction : ndarray, shape (n,)
        g of the gear mesh: its compression is g . q [m].
    constant_force : ndarray, shape (n,)
        Drive and load torques and gravity [N, N m].
    """

    dofs: DofMap
    mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    mesh_direction: np.ndarray
    constant_force: np.ndarray


def base_radii_m(config: SimulationConfig) -> tuple[float, float]:
    """Base-circle radii of pinion and gear, r_b = m z cos(alpha) / 2 [m]."""
    g = config.gears
    cos_a = math.cos(math.radians(g.pressure_angle_deg))
    return 0.5 * g.module_m * g.n_teeth_pinion * cos_a, 0.5 * g.module_m * g.n_teeth_gear * cos_a


def _add(k: np.ndarray, direction: np.ndarray, value: float) -> None:
    k += value * np.outer(direction, direction)


def _between(n: int, i: int, j: int | None) -> np.ndarray:
    g = np.zeros(n)
    g[i] = 1.0
    if j is not None:
        g[j] = -1.0
    return g


def assemble_structure(config: SimulationConfig) -> LinearStructure:
    """Masses, linear springs and dampers, mesh direction and constant loads of ``config``.

    The elements of its machine (``config.layout``, ``gearsim.config.machine``), in this
    order: the torsional links shaft by shaft, each body on its shaft's bearing stations,
    the bearings' dampers, pedestals and sprung masses (Table 2), the mesh damper.
    """
    machine = config.layout
    horizontal = tuple(b for b, s in enumerate(config.supports, 1) if s.has_horizontal_housing)
    d = machine_dof_map(machine, horizontal)
    n = d.n
    mass = np.zeros(n)
    k = np.zeros((n, n))
    c = np.zeros((n, n))

    for shaft in machine.shafts:
        for station in shaft.stations:
            mass[d.index(f"theta_{station.name}")] = station.inertia_kg_m2
    for body in machine.bodies:
        mass[d.index(f"x_{body.station}")] = body.mass_kg
        mass[d.index(f"y_{body.station}")] = body.mass_kg
    for b, support in enumerate(config.supports, start=1):
        mass[d.bearing(b, "x_shaft")] = support.shaft_station_mass_kg
        mass[d.bearing(b, "y_shaft")] = support.shaft_station_mass_kg
        mass[d.bearing(b, "x_pedestal")] = support.pedestal_mass_kg
        mass[d.bearing(b, "y_pedestal")] = support.pedestal_mass_kg
        mass[d.bearing(b, "y_casing")] = support.sprung_mass_kg
        if support.horizontal_sprung_mass_kg is not None:
            mass[d.bearing(b, "x_casing")] = support.horizontal_sprung_mass_kg

    def spring(a: str, b: str | None, stiffness: float, damping: float) -> None:
        g = _between(n, d.index(a), None if b is None else d.index(b))
        _add(k, g, stiffness)
        _add(c, g, damping)

    def ratio_damping(a: str, b: str, stiffness: float, ratio: float) -> float:
        lighter = min(mass[d.index(a)], mass[d.index(b)])
        return 2.0 * ratio * math.sqrt(stiffness * lighter)

    # Torsional chains (Table 1): segments and couplings between successive stations.
    for shaft in machine.shafts:
        for link, (st_a, st_b) in zip(shaft.links, itertools.pairwise(shaft.stations), strict=True):
            theta_a, theta_b = f"theta_{st_a.name}", f"theta_{st_b.name}"
            stiffness = link.stiffness_nm_per_rad
            damping = (
                ratio_damping(theta_a, theta_b, stiffness, link.damping_ratio)
                if link.damping_nm_s_per_rad is None
                else link.damping_nm_s_per_rad
            )
            spring(theta_a, theta_b, stiffness, damping)

    # Bodies (gears, rotors) on their shaft's two bearing stations (k_S), both directions.
    for body in machine.bodies:
        k_s = body.shaft_stiffness_n_per_m
        for axis in ("x", "y"):
            a = f"{axis}_{body.station}"
            if body.coupling == "beam":
                # The body's deflection from the chord of its two stations (mid-span).
                g = _between(n, d.index(a), None)
                for b in body.bearings:
                    g[d.index(f"{axis}_shaft{b}")] = -0.5
                # Critical damping of the body on the shaft's stiffness k_S.
                _add(k, g, k_s)
                _add(c, g, 2.0 * body.damping_ratio * math.sqrt(k_s * mass[d.index(a)]))
            else:
                for b in body.bearings:
                    s = f"{axis}_shaft{b}"
                    spring(a, s, k_s, ratio_damping(a, s, k_s, body.damping_ratio))

    # Bearings (damping only; contacts are nonlinear), pedestals, sprung masses (Table 2).
    for b, (bearing, support) in enumerate(zip(config.bearings, config.supports, strict=True), 1):
        for axis in ("x", "y"):
            spring(f"{axis}_shaft{b}", f"{axis}_pedestal{b}", 0.0, bearing.damping_n_s_per_m)
            spring(
                f"{axis}_pedestal{b}",
                None,
                support.pedestal_stiffness_n_per_m,
                support.pedestal_damping_n_s_per_m,
            )
        spring(
            f"y_casing{b}",
            f"y_pedestal{b}",
            support.sprung_stiffness_n_per_m,
            support.sprung_damping_n_s_per_m,
        )
        if support.has_horizontal_housing:
            spring(
                f"x_casing{b}",
                f"x_pedestal{b}",
                float(support.horizontal_sprung_stiffness_n_per_m or 0.0),
                float(support.horizontal_sprung_damping_n_s_per_m or 0.0),
            )

    # Gear mesh direction and damping (Eqs. 30-31); its stiffness varies and is in the kernel.
    g_mesh = np.zeros(n)
    load = config.operating.load_torque_nm
    drive = load
    pair = machine.gear_pair
    if pair is not None:
        r_bp, r_bg = base_radii_m(config)
        g_mesh[d.index(f"theta_{pair.pinion}")] = r_bp
        g_mesh[d.index(f"theta_{pair.gear}")] = -r_bg
        g_mesh[d.index(f"y_{pair.pinion}")] = -1.0
        g_mesh[d.index(f"y_{pair.gear}")] = 1.0
        _add(c, g_mesh, config.gears.mesh_damping_n_s_per_m)
        drive = load * r_bp / r_bg

    # Drive torque balances the load (through the mesh); gravity and radial loads along -y.
    force = np.zeros(n)
    force[d.index(f"theta_{machine.drive_station}")] += drive
    force[d.index(f"theta_{machine.load_station}")] -= load
    for i in d.vertical:
        force[i] -= mass[i] * machine.gravity_m_s2
    for b, site in enumerate(machine.bearings, start=1):
        if site.radial_load_n:
            force[d.bearing(b, "y_shaft")] -= site.radial_load_n

    return LinearStructure(
        dofs=d,
        mass=mass,
        stiffness=k,
        damping=c,
        mesh_direction=g_mesh,
        constant_force=force,
    )


def linear_stiffness(
    structure: LinearStructure,
    mean_mesh_stiffness_n_per_m: float,
    bearing_dofs: np.ndarray,
    bearing_stiffness: np.ndarray,
) -> np.ndarray:
    """K of the structure, the mean mesh stiffness and the given bearing stiffnesses [N/m].

    Parameters
    ----------
    structure : LinearStructure
    mean_mesh_stiffness_n_per_m : float
        Mean mesh stiffness along the line of action [N/m].
    bearing_dofs : ndarray (n_bearings, >= 4) int
        Per bearing: DOF of the shaft station x, y and of the pedestal x, y (the first four
        slots of the packed ``bear_i``).
    bearing_stiffness : ndarray (n_bearings, 2, 2)
        Stiffness of each bearing between its shaft station and pedestal, (x, y) [N/m].
    """
    k = structure.stiffness.copy()
    k += mean_mesh_stiffness_n_per_m * np.outer(structure.mesh_direction, structure.mesh_direction)
    for b in range(bearing_stiffness.shape[0]):
        kb = bearing_stiffness[b]
        shaft = [bearing_dofs[b, 0], bearing_dofs[b, 1]]
        ped = [bearing_dofs[b, 2], bearing_dofs[b, 3]]
        k[np.ix_(shaft, shaft)] += kb
        k[np.ix_(ped, ped)] += kb
        k[np.ix_(shaft, ped)] -= kb
        k[np.ix_(ped, shaft)] -= kb
    return k
