"""Machines as data: the UNSW gearbox as a machine, the public rigs' presets, validation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearsim.config import ConfigError, MachineConfig, SimulationConfig, preset, updated
from gearsim.config.gearbox import unsw_machine
from gearsim.config.presets import (
    CWRU_HOUSING_HZ,
    PRESET_RANGES,
    PRESETS,
    support_from_modes,
)
from gearsim.model import layout as kn
from gearsim.model.assembly import assemble_structure
from gearsim.model.compile import assemble_arrays
from gearsim.model.dofs import DOF_MAP, machine_dof_map
from gearsim.model.modal import modal_analysis
from gearsim.physics.bearing_kinematics import bearing_frequencies

# The UNSW gearbox's 34 DOF in state order (docs/model.md, "Degrees of freedom"): the two
# torsional chains, the gear bodies, then five per bearing.
PAPER_DOF = (
    "theta_flywheel1", "theta_shaft1", "theta_pinion", "theta_shaft2", "theta_encoder1",
    "theta_flywheel2", "theta_shaft4", "theta_gear", "theta_shaft3", "theta_encoder2",
    "x_pinion", "y_pinion", "x_gear", "y_gear",
    *(
        f"{q}{b}"
        for b in (1, 2, 3, 4)
        for q in ("x_shaft", "y_shaft", "x_pedestal", "y_pedestal", "y_casing")
    ),
)  # fmt: skip


def test_the_unsw_machine_has_the_papers_34_dof_in_their_order():
    # The golden hashes (tests/regression) hold the signals; this holds the map they need.
    machine = unsw_machine(SimulationConfig().rig, SimulationConfig().gears)
    assert machine_dof_map(machine).names == PAPER_DOF
    assert DOF_MAP.names == PAPER_DOF
    assert assemble_structure(SimulationConfig()).dofs.names == PAPER_DOF


@pytest.mark.parametrize("name", ["cwru", "mfpt", "single-bearing"])
def test_every_new_preset_is_a_two_bearing_machine_without_gears(name):
    config = preset(name)
    assert config.machine is not None and config.machine.gear_pair is None
    assert config.n_bearings == 2 == len(config.bearings) == len(config.supports)
    assert config.mesh_frequency_hz is None
    arrays = assemble_arrays(config)
    assert arrays.bear_i.shape[0] == 2
    # A machine without gears has a null mesh: no stiffness, damping or error to act.
    assert arrays.mesh_f[kn.MF_K_MEAN] == 0.0 and arrays.mesh_f[kn.MF_C_M] == 0.0
    assert not np.any(arrays.k_table) and not np.any(arrays.te_knots)


def test_presets_lists_the_public_rigs():
    assert {"unsw", "unsw-double-row", "cwru", "mfpt", "single-bearing"} <= set(PRESETS)


def test_cwru_fault_frequencies_are_the_published_multiples_of_shaft_speed():
    # CWRU Bearing Data Center, "Bearing information": 6205 BPFI 5.4152, BPFO 3.5848,
    # "BSF" (twice the ball spin) 4.7135; 6203 BPFI 4.9469, BPFO 3.0530, 3.9874. Four digits
    # are published, so 5e-4 relative.
    config = preset("cwru")
    published = {1: (5.4152, 3.5848, 4.7135), 2: (4.9469, 3.0530, 3.9874)}
    for number, (bpfi, bpfo, two_bsf) in published.items():
        b = config.bearings[number - 1]
        shaft = config.shaft_speed_of_bearing_hz(number)
        assert shaft == config.operating.output_speed_hz
        f = bearing_frequencies(
            b.n_balls_per_row, b.ball_diameter_m, b.pitch_diameter_m, b.contact_angle_deg, shaft
        )
        assert f.bpfi_hz / shaft == pytest.approx(bpfi, rel=5e-4)
        assert f.bpfo_hz / shaft == pytest.approx(bpfo, rel=5e-4)
        assert f.two_bsf_hz / shaft == pytest.approx(two_bsf, rel=5e-4)


def test_cwru_housing_modes_sit_at_the_identified_frequencies():
    # Identified from normal_0_97 (benchmarks/identify_cwru.py): 4148 Hz (DE), 4160 Hz (FE).
    # support_from_modes sets them for the two-mass support alone; the bearing and the
    # rotor couple them to the rest by under 1 % (a stiff mode on a soft pedestal).
    freqs = np.array(modal_analysis(preset("cwru")).frequencies_hz)
    for target in CWRU_HOUSING_HZ.values():
        assert np.min(np.abs(freqs / target - 1.0)) < 0.01


def test_support_from_modes_inverts_the_two_mass_formulae():
    s = support_from_modes(
        shaft_station_mass_kg=0.5,
        pedestal_mass_kg=10.0,
        pedestal_hz=500.0,
        pedestal_damping_ratio=0.1,
        sprung_mass_kg=1.0,
        housing_hz=4000.0,
        housing_damping_ratio=0.02,
    )
    m_rel = 10.0 / 11.0
    assert math.sqrt(s.pedestal_stiffness_n_per_m / 10.0) / (2 * math.pi) == pytest.approx(500.0)
    assert math.sqrt(s.sprung_stiffness_n_per_m / m_rel) / (2 * math.pi) == pytest.approx(4000.0)
    zeta = s.sprung_damping_n_s_per_m / (2 * math.sqrt(s.sprung_stiffness_n_per_m * m_rel))
    assert zeta == pytest.approx(0.02)


def test_preset_ranges_hold_the_preset_values_and_are_paths_a_sweep_takes():
    from gearsim.dataset.plan import _read
    from gearsim.dataset.spec import resolve_path

    for name, ranges in PRESET_RANGES.items():
        config = preset(name)
        for path, (low, high) in ranges.items():
            assert low < high, path
            resolve_path(path)  # a path a dataset sweep takes
            if name == "cwru":  # every cwru value sits inside its range
                assert low <= _read(config, path) <= high, path
            changed = updated(config, {path.replace("[*]", ".*"): low + 0.3 * (high - low)})
            assert changed != config, path


def test_bearings_are_named_by_the_machine():
    config = updated(preset("cwru"), {"fault.kind": "outer", "fault.bearing": "FE"})
    assert config.fault.bearing == 2
    assert config.bearing_number("DE") == 1
    with pytest.raises(
        ConfigError, match=r"fault\.bearing: unknown bearing 'NDE'; allowed: DE, FE"
    ):
        updated(preset("cwru"), {"fault.bearing": "NDE"})
    with pytest.raises(ConfigError, match=r"fault\.bearing: must be 1\.\.2"):
        updated(preset("cwru"), {"fault.bearing": 3})
    sensors = updated(preset("cwru"), {"sensors": ["DE", {"bearing": "FE"}]}).channels
    assert [c.channel_name for c in sensors] == ["DE", "FE"]
    assert [c.bearing for c in sensors] == [1, 2]


def test_a_star_path_covers_the_machines_bearings():
    config = updated(preset("cwru"), {"bearings.*.clearance_m": 1e-6})
    assert [b.clearance_m for b in config.bearings] == [1e-6, 1e-6]


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"reference_shaft": "spindle"}, "reference_shaft: unknown shaft 'spindle'"),
        ({"drive_station": "pulley"}, "drive_station: unknown station 'pulley'"),
        ({"bearings": [{"name": "DE", "shaft": "motor"}]}, "bodies: body 'rotor' names bearing 2"),
        (
            {"bearings": [{"name": "DE", "shaft": "motor"}, {"name": "DE", "shaft": "motor"}]},
            "bearings: every bearing needs its own name",
        ),
    ],
)
def test_a_machine_that_does_not_hold_together_is_refused(change, message):
    data = preset("cwru").machine.model_dump()
    data.update(change)
    with pytest.raises(ValueError, match=message):
        MachineConfig.model_validate(data)


def test_a_shaft_needs_one_link_between_stations():
    data = preset("cwru").machine.model_dump()
    data["shafts"][0]["links"] = []
    with pytest.raises(ValueError, match="links: shaft 'motor' has 2 stations and needs 1 links"):
        MachineConfig.model_validate(data)


def test_the_bearings_must_match_the_machine():
    with pytest.raises(ConfigError, match="bearings: the machine 'cwru' has 2 bearings, got 4"):
        updated(preset("cwru"), {"bearings": [{}, {}, {}, {}]})


def test_a_rotor_unbalance_makes_the_once_per_revolution_line():
    # A mass unbalance m e turning with the shaft is a force m e w^2 at the shaft frequency
    # (Sawalhi & Randall 2008 leave it out; any rotordynamics text, e.g. Friswell et al.,
    # Dynamics of Rotating Machines, Sec. 3.6): the housing's acceleration gains a line
    # there. 20 dB is far below the line's height over the no-unbalance spectrum.
    from gearsim.simulate import simulate

    base = updated(
        preset("cwru"),
        {"sampling.duration_s": 1.0, "noise.kind": "off", "solver.settle_s": 0.05},
    )
    data = base.machine.model_dump()
    data["bodies"][0]["unbalance_kg_m"] = 2e-4
    unbalanced = base.model_copy(update={"machine": MachineConfig.model_validate(data)})
    shaft_hz = base.operating.output_speed_hz
    lines = []
    for config in (base, unbalanced):
        x = simulate(config).clean_acceleration
        spectrum = np.abs(np.fft.rfft(x * np.hanning(x.size)))
        freqs = np.fft.rfftfreq(x.size, 1.0 / config.sampling.fs_hz)
        lines.append(spectrum[np.argmin(np.abs(freqs - shaft_hz))])
    assert 20 * math.log10(lines[1] / lines[0]) > 20.0


def test_a_horizontal_housing_resonance_adds_its_dof_and_mode():
    # The two-mass mode of support_from_modes, in x: sqrt(k_r (1/m_r + 1/m_p)) / 2 pi; the
    # bearing couples it to the rest by under 1 % as in y. A horizontal accelerometer then
    # reads the housing, not the pedestal.
    base = preset("cwru")
    k_r = (10.0 / 11.0) * (2 * math.pi * 3000.0) ** 2
    horizontal = {
        "supports.1.horizontal_sprung_mass_kg": 1.0,
        "supports.1.horizontal_sprung_stiffness_n_per_m": k_r,
        "supports.1.horizontal_sprung_damping_n_s_per_m": 500.0,
        "sensors": [{"bearing": "DE", "direction": "horizontal"}],
    }
    config = updated(base, horizontal)
    structure = assemble_structure(config)
    assert structure.dofs.n == assemble_structure(base).dofs.n + 1
    names = structure.dofs.names
    assert names.index("x_casing1") == names.index("y_casing1") + 1
    freqs = np.array(modal_analysis(config).frequencies_hz)
    assert np.min(np.abs(freqs / 3000.0 - 1.0)) < 0.01
    assert np.min(np.abs(np.array(modal_analysis(base).frequencies_hz) / 3000.0 - 1.0)) > 0.05
    from gearsim.integrate.solve import sensor_dofs
    from gearsim.model.compile import compile_model

    dofs, _ = sensor_dofs(compile_model(updated(config, {"sampling.duration_s": 0.01})))
    assert [names[i] for i in dofs] == ["x_casing1"]
    with pytest.raises(ConfigError, match="horizontal_sprung_mass_kg: give the horizontal"):
        updated(base, {"supports.1.horizontal_sprung_mass_kg": 1.0})


def test_a_shaft_in_a_large_clearance_rests_on_its_lowest_balls():
    # 20 um of radial clearance (ISO 5753-1 group N tops out there for a 6205): the linear
    # guess leaves the shaft in the gap, where no ball touches; the equilibrium must still
    # be found, with the shaft fallen through the gap onto the balls below it: its drop
    # below the pedestal is the clearance plus the Hertzian approach at some 40 N, a few um.
    from gearsim.model.compile import compile_model

    clearance = 20e-6
    config = updated(preset("cwru"), {"bearings.*.clearance_m": clearance})
    model = compile_model(config)
    q = model.y0[: model.dofs.n]
    for b in (1, 2):
        drop = q[model.dofs.bearing(b, "y_shaft")] - q[model.dofs.bearing(b, "y_pedestal")]
        assert -clearance - 10e-6 < drop < -clearance


def test_a_machine_entry_is_changed_and_swept_by_its_number():
    # machine.bodies.1.mass_kg names the first body's mass, in --set/updated and in a
    # dataset sweep alike; a number beyond the list, or none, is refused in one line.
    from gearsim.dataset.plan import plan_cases
    from gearsim.dataset.spec import resolve_path, spec_from_dict

    config = updated(preset("cwru"), {"machine.bodies.1.mass_kg": 4.5})
    assert config.machine.bodies[0].mass_kg == 4.5
    assert config.machine.bodies[0].shaft_stiffness_n_per_m == 2.6e7  # the rest kept
    with pytest.raises(ConfigError, match=r"machine\.bodies: keys must be entry numbers 1\.\.1"):
        updated(preset("cwru"), {"machine.bodies.2.mass_kg": 4.5})
    with pytest.raises(ValueError, match="bodies is a list of tables; name one by its number"):
        resolve_path("machine.bodies.mass_kg")
    spec = spec_from_dict(
        {
            "dataset": {"seed": 3, "preset": "cwru", "n_samples": 4096},
            "sweep": {"machine.bodies[1].unbalance_kg_m": {"min": 0.0, "max": 2e-4}},
            "classes": [{"fault": "outer", "count": 4}],
        }
    )
    drawn = [c.config.machine.bodies[0].unbalance_kg_m for c in plan_cases(spec)]
    assert len(set(drawn)) == 4 and all(0.0 <= u <= 2e-4 for u in drawn)
    assert [c.params["machine.bodies[1].unbalance_kg_m"] for c in plan_cases(spec)] == drawn
