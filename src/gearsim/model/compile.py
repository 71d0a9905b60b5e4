"""compile_model(config): everything the kernel reads, as plain arrays.

The steps, each a function of the previous one's output:

1. the linear structure (``assembly``);
2. the random paths fixed by the seed: ball slip and the TE random term, on time grids that
   do not depend on the solver step;
3. the packed bearing, fault and mesh parameters;
4. the static equilibrium at the start time (``equilibrium``), and the bearings' contact
   stiffness linearised about it;
5. the state matrix A of the linearised system.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from gearsim.config.errors import ConfigError
from gearsim.config.models import BearingConfig, SimulationConfig
from gearsim.config.seeds import SeedStream, stream_rng
from gearsim.model import layout as kn
from gearsim.model.arrays import CompiledModel
from gearsim.model.assembly import (
    LinearStructure,
    assemble_structure,
    base_radii_m,
    linear_stiffness,
)
from gearsim.model.blas import single_threaded_blas
from gearsim.model.equilibrium import linearise_bearings, solve_static_equilibrium
from gearsim.model.fault_kinds import healthy_fault, pack_fault
from gearsim.model.mesh_table import mesh_stiffness_for_config
from gearsim.physics.bearing_kinematics import cage_speed_hz
from gearsim.physics.contact_stiffness import (
    BEARING_STEEL_POISSON_RATIO,
    BEARING_STEEL_YOUNGS_MODULUS_PA,
    ISO281_GROOVE_CONFORMITY,
    ball_bearing_hertz_constant,
)
from gearsim.physics.slip import slip_offset_knots_rad
from gearsim.physics.spall import race_radii_m
from gearsim.physics.transmission_error import te_noise_knots_m

__all__ = [
    "CompiledModel",
    "assemble_arrays",
    "compile_model",
    "hertz_constant_n_per_m1_5",
]


def _mesh_stiffness_table(config: SimulationConfig) -> tuple[np.ndarray, int]:
    """Mesh stiffness [N/m] over one mesh period, or over the faulty wheel's revolution
    (z_f periods) with a tooth fault; transitions rounded (see GearConfig). Returns the table
    and the number of mesh periods it spans."""
    gears = config.gears
    fault = gears.tooth_fault
    n_phase = 256
    if fault.kind == "none":
        table = np.asarray(
            mesh_stiffness_for_config(gears, config.operating.load_torque_nm, n_phase=n_phase),
            dtype=float,
        )
        cycles = 1
    else:
        from gearsim.physics.tooth_faults import ToothFault, mesh_stiffness_with_tooth_fault

        try:
            table = np.asarray(
                mesh_stiffness_with_tooth_fault(
                    gears.n_teeth_pinion,
                    gears.n_teeth_gear,
                    gears.module_m,
                    gears.pressure_angle_deg,
                    gears.face_width_m,
                    gears.youngs_modulus_pa,
                    gears.poisson_ratio,
                    load_nm=max(config.operating.load_torque_nm, 1.0),
                    fault=ToothFault(
                        kind=fault.kind,
                        gear=fault.gear,
                        size_m=fault.size_m,
                        width_fraction=fault.width_fraction,
                        position_fraction=fault.position_fraction,
                        crack_angle_deg=fault.crack_angle_deg,
                    ),
                    n_phase=n_phase,
                ),
                dtype=float,
            )
        except ValueError as exc:
            raise ConfigError(f"gears.tooth_fault.{exc}") from None
        cycles = table.shape[0] // n_phase
    fraction = gears.mesh_transition_fraction / cycles
    return np.ascontiguousarray(smooth_periodic(table, fraction), dtype=float), cycles


def smooth_periodic(values: np.ndarray, fraction: float) -> np.ndarray:
    """Circular convolution with a unit-area Hann window spanning ``fraction`` of the period.

    The mean is preserved exactly; ``fraction`` = 0 returns the values unchanged.
    """
    n = values.shape[0]
    width = int(round(fraction * n))
    if width < 2:
        return values.copy()
    window = np.hanning(width + 2)[1:-1]
    kernel = np.zeros(n)
    kernel[:width] = window / window.sum()
    kernel = np.roll(kernel, -(width // 2))
    return np.fft.irfft(np.fft.rfft(values) * np.fft.rfft(kernel), n)


def compile_model(config: SimulationConfig) -> CompiledModel:
    """Build every array the kernels need for ``config``, from its exact static equilibrium.

    Parameters
    ----------
    config : SimulationConfig

    Returns
    -------
    CompiledModel
        Ready to integrate (``is_ready``).

    Notes
    -----
    The healthy equilibrium comes first: it fixes the load zones, where the fault and the
    rough arc are placed. The bearings are linearised about it (the linear part A), and the
    equilibrium with the fault in place is the initial state.
    """
    with single_threaded_blas():
        return _compile(config)


def _compile(config: SimulationConfig) -> CompiledModel:
    arrays = assemble_arrays(config)
    t_start = arrays.t_start_s
    q_healthy = solve_static_equilibrium(arrays, t_start)
    bear_i = arrays.bear_i
    n_bear = bear_i.shape[0]
    load_zone = np.zeros(n_bear)
    for b in range(n_bear):
        dx = q_healthy[bear_i[b, kn.BI_XS]] - q_healthy[bear_i[b, kn.BI_XP]]
        dy = q_healthy[bear_i[b, kn.BI_YS]] - q_healthy[bear_i[b, kn.BI_YP]]
        load_zone[b] = math.atan2(dy, dx)
    bear_f = arrays.bear_f.copy()
    fault_i, fault_f = pack_fault(config, load_zone, bear_f, arrays.ang_tab)
    rough_i, rough_f, rough_profile = _pack_roughness(
        config, load_zone, stream_rng(config.seed, SeedStream.ROUGHNESS)
    )
    placed = replace(
        arrays,
        load_zone_rad=load_zone,
        bear_f=bear_f,
        fault_i=fault_i,
        fault_f=fault_f,
        rough_i=rough_i,
        rough_f=rough_f,
        rough_profile=rough_profile,
    )
    k_lin = linearise_bearings(placed, q_healthy, t_start)
    for b in range(n_bear):
        bear_f[b, kn.BF_KXX] = k_lin[b, 0, 0]
        bear_f[b, kn.BF_KXY] = k_lin[b, 0, 1]
        bear_f[b, kn.BF_KYX] = k_lin[b, 1, 0]
        bear_f[b, kn.BF_KYY] = k_lin[b, 1, 1]
    q0 = (
        solve_static_equilibrium(placed, t_start, q_guess=q_healthy)
        if (config.fault.kind != "none" or config.roughness.race != "none")
        else q_healthy
    )
    return replace(
        placed,
        y0=np.concatenate([q0, np.zeros(arrays.dofs.n)]),
        a_matrix=state_matrix(placed),
    )


def assemble_arrays(config: SimulationConfig) -> CompiledModel:
    """The arrays of ``config`` before the equilibrium: structure, bearings, mesh, shaft angle.

    The result has no fault placed (that needs the load zones of the equilibrium), and
    ``y0``/``a_matrix`` are None; :func:`compile_model` completes it.
    """
    structure = assemble_structure(config)
    fs = config.sampling.fs_hz
    n_settle = round(config.solver.settle_s * fs)
    t_start = -n_settle / fs
    t_end = config.sampling.samples / fs
    ang_tab, ang_f = shaft_angle_table(config, t_start, t_end)
    bear_i, bear_f, ball_cs, slip = _pack_bearings(
        config,
        structure,
        theta_start=float(ang_tab[0, 0]),
        theta_span=float(ang_tab[-1, 0] - ang_tab[0, 0]),
        rng=stream_rng(config.seed, SeedStream.SLIP),
    )
    mesh_i, mesh_f, k_table, te_knots = _pack_mesh(
        config,
        structure,
        t_start,
        t_end - t_start,
        stream_rng(config.seed, SeedStream.TRANSMISSION_ERROR),
    )
    healthy_fault_i, healthy_fault_f = healthy_fault()
    return CompiledModel(
        config=config,
        dofs=structure.dofs,
        structure=structure,
        t_start_s=t_start,
        n_settle=n_settle,
        inv_mass=1.0 / structure.mass,
        f_const=structure.constant_force.copy(),
        f_alpha=inertia_torque_coefficients(config, structure),
        bear_i=bear_i,
        bear_f=bear_f,
        ball_cs=ball_cs,
        slip=slip,
        fault_i=healthy_fault_i,
        load_zone_rad=np.zeros(len(config.bearings)),
        fault_f=healthy_fault_f,
        rough_i=np.zeros(2, dtype=np.int64),
        rough_f=np.zeros(2),
        rough_profile=np.zeros(2),
        mesh_i=mesh_i,
        mesh_f=mesh_f,
        k_table=k_table,
        te_knots=te_knots,
        ang_tab=ang_tab,
        ang_f=ang_f,
    )


def hertz_constant_n_per_m1_5(bearing: BearingConfig) -> float:
    """k_b of one bearing: its configured value, or computed from its geometry [N/m^1.5].

    Parameters
    ----------
    bearing : BearingConfig
        ``hertz_constant_n_per_m1_5 = 'geometry'`` (a catalogue preset's default) computes
        k_b by :func:`gearsim.physics.contact_stiffness.ball_bearing_hertz_constant` from the
        ball and pitch diameters, the contact angle, the groove conformities and the elastic
        constants (ISO 281's conformities and bearing steel where they are None).

    Returns
    -------
    float
        Load-deflection factor of one ball between its two races [N/m^1.5].
    """
    if bearing.hertz_constant_n_per_m1_5 != "geometry":
        return float(bearing.hertz_constant_n_per_m1_5)
    inner, outer = bearing.groove_conformity or ISO281_GROOVE_CONFORMITY
    modulus = bearing.contact_youngs_modulus_pa
    poisson = bearing.contact_poisson_ratio
    return ball_bearing_hertz_constant(
        bearing.ball_diameter_m,
        bearing.pitch_diameter_m,
        bearing.contact_angle_deg,
        inner,
        outer,
        BEARING_STEEL_YOUNGS_MODULUS_PA if modulus is None else modulus,
        BEARING_STEEL_POISSON_RATIO if poisson is None else poisson,
    )


def _pack_bearings(
    config: SimulationConfig,
    structure: LinearStructure,
    theta_start: float,
    theta_span: float,
    rng: np.random.Generator,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """bear_i, bear_f, ball_cs and the slip table; every angle a multiple of the reference
    shaft's (``theta_start`` and ``theta_span`` of the run [rad])."""
    d = structure.dofs
    n_bear = len(config.bearings)
    n_max = max(b.n_balls_per_row for b in config.bearings)
    bear_i = np.zeros((n_bear, 6), dtype=np.int64)
    bear_f = np.zeros((n_bear, kn.BF_SIZE))
    ball_cs = np.zeros((n_bear, 2, n_max))  # cos, sin of each ball's place in the cage
    for b, bearing in enumerate(config.bearings):
        number = b + 1
        bear_i[b, kn.BI_XS] = d.bearing(number, "x_shaft")
        bear_i[b, kn.BI_YS] = d.bearing(number, "y_shaft")
        bear_i[b, kn.BI_XP] = d.bearing(number, "x_pedestal")
        bear_i[b, kn.BI_YP] = d.bearing(number, "y_pedestal")
        bear_i[b, kn.BI_NBALLS] = bearing.n_balls_per_row
        bear_i[b, kn.BI_NROWS] = bearing.n_rows
        cage_ratio = config.shaft_ratio_of_bearing(number) * cage_speed_hz(
            1.0, bearing.ball_diameter_m, bearing.pitch_diameter_m, bearing.contact_angle_deg
        )
        bear_f[b, kn.BF_KB] = hertz_constant_n_per_m1_5(bearing)
        bear_f[b, kn.BF_CLEARANCE] = bearing.clearance_m
        bear_f[b, kn.BF_COS_ALPHA] = math.cos(math.radians(bearing.contact_angle_deg))
        bear_f[b, kn.BF_CAGE_RATIO] = cage_ratio
        # One slip knot per ball pass: n_balls |cage angle| / 2 pi knots per radian of shaft.
        bear_f[b, kn.BF_SLIP_PER_RAD] = bearing.n_balls_per_row * abs(cage_ratio) / (2 * math.pi)
        bear_f[b, kn.BF_SLIP_THETA0] = theta_start
        angles = 2.0 * math.pi * np.arange(bearing.n_balls_per_row) / bearing.n_balls_per_row
        ball_cs[b, 0, : bearing.n_balls_per_row] = np.cos(angles)
        ball_cs[b, 1, : bearing.n_balls_per_row] = np.sin(angles)
    n_knots = int(math.ceil(theta_span * bear_f[:, kn.BF_SLIP_PER_RAD].max())) + 3
    slip = np.zeros((n_bear, n_knots, n_max))
    for b, bearing in enumerate(config.bearings):
        slip[b, :, : bearing.n_balls_per_row] = slip_offset_knots_rad(
            rng, n_knots, bearing.n_balls_per_row, config.slip.slip_percent
        )
    return bear_i, bear_f, ball_cs, slip


def _pack_mesh(
    config: SimulationConfig,
    structure: LinearStructure,
    t_start: float,
    span: float,
    rng: np.random.Generator,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """mesh_i, mesh_f, the mesh-stiffness table and the TE noise knots (gear mesh,
    transmission error and unbalance), for a run of ``span`` seconds from ``t_start``.

    The two body slots of the force field are the machine's bodies: the first turns
    forwards at its shaft's ratio, the second (if any) backwards with the reference shaft.
    A machine without gears has a null mesh: zero stiffness, damping and transmission
    error, so its mesh force is exactly zero, and the second slot repeats the first body
    with no unbalance.
    """
    d = structure.dofs
    machine = config.layout
    if machine.gear_pair is None:
        return _pack_no_mesh(config, structure)
    gears = config.gears
    r_bp, r_bg = base_radii_m(config)
    k_table, table_cycles = _mesh_stiffness_table(config)
    pinion, gear = machine.gear_pair.pinion, machine.gear_pair.gear
    mesh_i = np.array(
        [
            d.index(f"theta_{pinion}"),
            d.index(f"theta_{gear}"),
            d.index(f"y_{pinion}"),
            d.index(f"y_{gear}"),
            d.index(f"x_{pinion}"),
            d.index(f"x_{gear}"),
        ],
        dtype=np.int64,
    )
    n_te = int(math.ceil(span * gears.te_noise_rate_hz)) + 3
    te_knots = te_noise_knots_m(rng, n_te, gears.te_noise_m)
    mesh_f = np.zeros(kn.MF_SIZE)
    mesh_f[kn.MF_RBP] = r_bp
    mesh_f[kn.MF_RBG] = r_bg
    mesh_f[kn.MF_K_MEAN] = float(np.mean(k_table))
    mesh_f[kn.MF_C_M] = gears.mesh_damping_n_s_per_m
    mesh_f[kn.MF_TEETH_OUT] = gears.n_teeth_gear
    mesh_f[kn.MF_TEETH_IN] = gears.n_teeth_pinion
    mesh_f[kn.MF_IN_RATIO] = gears.n_teeth_gear / gears.n_teeth_pinion
    mesh_f[kn.MF_RUNOUT] = gears.runout_m
    mesh_f[kn.MF_RUNOUT_PHASE] = gears.runout_phase_rad
    mesh_f[kn.MF_PROFILE] = gears.profile_error_m
    mesh_f[kn.MF_PROFILE_PHASE] = gears.profile_phase_rad
    mesh_f[kn.MF_NOISE_T0] = t_start
    mesh_f[kn.MF_NOISE_RATE] = gears.te_noise_rate_hz
    mesh_f[kn.MF_TABLE_CYCLES] = table_cycles
    first, second = (machine.bodies + machine.bodies)[:2]
    mesh_f[kn.MF_UNB_IN] = first.unbalance_kg_m
    mesh_f[kn.MF_UNB_IN_PHASE] = math.radians(first.unbalance_phase_deg)
    mesh_f[kn.MF_UNB_OUT] = second.unbalance_kg_m
    mesh_f[kn.MF_UNB_OUT_PHASE] = math.radians(second.unbalance_phase_deg)
    return mesh_i, mesh_f, k_table, te_knots


def _pack_no_mesh(
    config: SimulationConfig, structure: LinearStructure
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The mesh arrays of a machine without gears: a null mesh on its one body."""
    d = structure.dofs
    machine = config.layout
    body = machine.bodies[0]
    rotor = [d.index(f"theta_{body.station}"), d.index(f"y_{body.station}")]
    x = d.index(f"x_{body.station}")
    mesh_i = np.array([rotor[0], rotor[0], rotor[1], rotor[1], x, x], dtype=np.int64)
    mesh_f = np.zeros(kn.MF_SIZE)
    mesh_f[kn.MF_TEETH_OUT] = 1.0
    mesh_f[kn.MF_TEETH_IN] = 1.0
    mesh_f[kn.MF_IN_RATIO] = abs(machine.station_shaft(body.station).speed_ratio)
    mesh_f[kn.MF_TABLE_CYCLES] = 1.0
    mesh_f[kn.MF_NOISE_RATE] = 1.0
    mesh_f[kn.MF_UNB_IN] = body.unbalance_kg_m
    mesh_f[kn.MF_UNB_IN_PHASE] = math.radians(body.unbalance_phase_deg)
    return mesh_i, mesh_f, np.zeros(2), np.zeros(1)


def shaft_angle_table(
    config: SimulationConfig, t_start: float, t_end: float
) -> tuple[np.ndarray, np.ndarray]:
    """Output-shaft angle, speed and acceleration on a grid at the sampling rate.

    Returns ``ang_tab`` (n, 3) [rad, rad/s, rad/s^2] at t = t_start + k / fs and
    ``ang_f`` = (t_start, fs). The angle is the trapezoidal integral of the speed, which is
    exact for the piecewise-linear speed the kernel interpolates, and is 0 at t = 0.
    """
    fs = config.sampling.fs_hz
    n = int(math.ceil((t_end - t_start) * fs)) + 4
    t = t_start + np.arange(n) / fs
    duration = config.sampling.samples / fs
    omega = 2.0 * math.pi * config.operating.speed_hz(t, duration_s=duration)
    theta = np.concatenate([[0.0], np.cumsum(0.5 * (omega[1:] + omega[:-1]) / fs)])
    k0 = round(-t_start * fs)
    theta -= theta[k0]
    alpha = np.gradient(omega, 1.0 / fs)
    return np.ascontiguousarray(np.column_stack([theta, omega, alpha])), np.array([t_start, fs])


def inertia_torque_coefficients(config: SimulationConfig, structure: LinearStructure) -> np.ndarray:
    """Torque on each DOF per unit output-shaft acceleration [N m s^2/rad].

    The DOF are deviations from the nominal rotation; when the nominal speed changes, every
    inertia needs J alpha. The drive at flywheel 1 supplies the whole train's need (a motor
    that follows the speed profile), each inertia receives -J alpha: no net torque on the
    free rotation, so the profile is followed without drift.
    """
    d = structure.dofs
    machine = config.layout
    drive_shaft = machine.station_shaft(machine.drive_station)
    ratio_drive = abs(drive_shaft.speed_ratio)
    coeff = np.zeros(d.n)
    drive = 0.0
    for shaft in machine.shafts:
        ratio = abs(shaft.speed_ratio)
        on_drive_shaft = shaft.name == drive_shaft.name
        for station in shaft.stations:
            i = d.index(f"theta_{station.name}")
            coeff[i] = -structure.mass[i] * ratio
            drive += structure.mass[i] * ratio * (1.0 if on_drive_shaft else 1.0 / ratio_drive)
    coeff[d.index(f"theta_{machine.drive_station}")] += drive
    return coeff


def _pack_roughness(
    config: SimulationConfig, load_zone_rad: np.ndarray, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """rough_i, rough_f and the depth profile of a rough race (placed from the load zones)."""
    rough = config.roughness
    rough_i, rough_f, rough_profile = np.zeros(2, dtype=np.int64), np.zeros(2), np.zeros(2)
    if rough.race == "none":
        return rough_i, rough_f, rough_profile
    from gearsim.physics.roughness import race_roughness_profile_m

    b = rough.bearing - 1
    bearing = config.bearings[b]
    r_i, r_o = race_radii_m(bearing.ball_diameter_m, bearing.pitch_diameter_m)
    try:
        profile = race_roughness_profile_m(
            rng,
            rms_m=rough.rms_m,
            correlation_length_m=rough.correlation_length_m,
            race_radius_m=r_o if rough.race == "outer" else r_i,
            arc_start_rad=0.0,
            arc_extent_rad=math.radians(rough.arc_extent_deg),
        )
    except ValueError as exc:
        raise ConfigError(f"roughness.{exc}") from None
    rough_profile = np.ascontiguousarray(profile, dtype=float)
    rough_i[kn.RI_RACE] = kn.ROUGH_OUTER if rough.race == "outer" else kn.ROUGH_INNER
    rough_i[kn.RI_BEARING] = b
    rough_f[kn.RF_ORIGIN] = load_zone_rad[b] + math.radians(rough.arc_start_deg)
    if rough.race == "inner":
        rough_f[kn.RF_SHAFT_RATIO] = config.shaft_ratio_of_bearing(rough.bearing)
    return rough_i, rough_f, rough_profile


def state_matrix(model: CompiledModel) -> np.ndarray:
    """A = [[0, I], [-M^-1 K_lin, -M^-1 C]] of the system linearised about equilibrium."""
    s = model.structure
    n = s.mass.shape[0]
    bf = model.bear_f
    bearings = np.stack(
        [
            np.array([[bf[b, kn.BF_KXX], bf[b, kn.BF_KXY]], [bf[b, kn.BF_KYX], bf[b, kn.BF_KYY]]])
            for b in range(bf.shape[0])
        ]
    )
    k = linear_stiffness(s, model.mesh_f[kn.MF_K_MEAN], model.bear_i, bearings)
    a = np.zeros((2 * n, 2 * n))
    a[:n, n:] = np.eye(n)
    a[n:, :n] = -k / s.mass[:, None]
    a[n:, n:] = -s.damping / s.mass[:, None]
    return a
