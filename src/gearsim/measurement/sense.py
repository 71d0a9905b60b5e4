"""sense(): from the integrated dynamics to what the instruments record.

The accelerometer reads the casing (or pedestal) acceleration that ``solve`` computed, through
its mounting when one is set (``gearsim.measurement.mounting``), plus measurement noise at the
configured signal-to-noise ratio; the tacho marks each revolution of the output shaft. Because
the noise has a random stream of its own (``SeedStream.NOISE``), one solution can be sensed at
several noise levels without integrating it again.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np

from gearsim._version import __version__
from gearsim.config.io import config_hash, config_to_toml
from gearsim.config.seeds import channel_noise_rng
from gearsim.integrate.solve import Solution
from gearsim.measurement.mounting import DEFAULT_MOUNTING_DAMPING_RATIO, mounted_acceleration
from gearsim.measurement.noise import add_noise
from gearsim.measurement.tacho import tacho_from_angle
from gearsim.model.compile import CompiledModel
from gearsim.physics.bearing_kinematics import bearing_frequencies
from gearsim.signal import Signal

__all__ = ["sense"]


def sense(
    solution: Solution,
    model: CompiledModel,
    *,
    noise_kind: Literal["pink", "white", "off"] | None = None,
    snr_db: float | None = None,
    wall_time_s: float | None = None,
) -> Signal:
    """Record one integrated run: the noisy accelerometer signal, the tacho and the metadata.

    Parameters
    ----------
    solution : Solution
        The output of :func:`gearsim.integrate.solve.solve` for ``model``.
    model : CompiledModel
        The compiled model that was integrated (its config fixes the sensor and the noise).
    noise_kind : {'pink', 'white', 'off'}, optional
        Overrides ``config.noise.kind``.
    snr_db : float, optional
        Overrides ``config.noise.snr_db``: signal-to-noise ratio against the total power of
        the clean signal [dB].
    wall_time_s : float, optional
        Time the simulation took, recorded in the metadata [s].

    Returns
    -------
    Signal
        ``config`` is the model's, with the noise overrides applied.
    """
    config = model.config
    changes = {}
    if noise_kind is not None:
        changes["kind"] = noise_kind
    if snr_db is not None:
        changes["snr_db"] = float(snr_db)
    if changes:
        config = config.model_copy(
            update={"noise": config.noise.model_validate({**config.noise.model_dump(), **changes})}
        )
    n = solution.acceleration.shape[0]
    fs = config.sampling.fs_hz
    clean = solution.acceleration
    channels = solution.channel_acceleration
    if channels is None:
        channels = clean[:, None]
    if config.sensor.mounting_resonance_hz is not None:
        damping = config.sensor.mounting_damping_ratio
        channels = mounted_acceleration(
            channels,
            config.sensor.mounting_resonance_hz,
            DEFAULT_MOUNTING_DAMPING_RATIO if damping is None else damping,
            fs,
        )
        clean = np.ascontiguousarray(channels[:, 0])
    noisy, achieved = add_noise(
        clean, channel_noise_rng(config.seed, 0), config.noise.kind, config.noise.snr_db
    )
    noisy_channels = np.empty_like(channels)
    noisy_channels[:, 0] = noisy
    achieved_all = [achieved]
    for q in range(1, channels.shape[1]):
        noisy_channels[:, q], snr_q = add_noise(
            np.ascontiguousarray(channels[:, q]),
            channel_noise_rng(config.seed, q),
            config.noise.kind,
            config.noise.snr_db,
        )
        achieved_all.append(snr_q)
    t = np.arange(n) / fs
    tacho, tacho_times = tacho_from_angle(t, model.output_shaft_angle_rad(n))
    return Signal(
        acceleration=noisy,
        clean_acceleration=clean,
        time=t,
        tacho=tacho,
        tacho_times_s=tacho_times,
        fs=fs,
        config=config,
        metadata=_metadata(config, model, solution, achieved_all, __version__, wall_time_s),
        states=solution.states,
        dof_names=model.dofs.names,
        channel_acceleration=noisy_channels,
        channel_clean_acceleration=channels,
    )


def _metadata(
    config: Any,
    model: CompiledModel,
    solution: Solution,
    achieved_snr_db: list[float],
    version: str,
    wall_time_s: float | None,
) -> dict[str, Any]:
    dofs = solution.sensor_dofs or (solution.sensor_dof,)
    channels = [
        {
            "name": channel.channel_name,
            "bearing": channel.bearing,
            "direction": channel.direction,
            "dof": model.dofs.names[dof],
            "achieved_snr_db": snr,
            "bearing_frequencies_hz": _bearing_frequencies(config, channel.bearing),
        }
        for channel, dof, snr in zip(config.channels, dofs, achieved_snr_db, strict=True)
    ]
    return {
        "seed": config.seed,
        "gearsim_version": version,
        "config_hash": config_hash(config),
        "config_toml": config_to_toml(config),
        "achieved_snr_db": achieved_snr_db[0],
        "sensor_dof": model.dofs.names[solution.sensor_dof],
        "sensor_bearing": config.sensor_bearing,
        "mesh_frequency_hz": config.mesh_frequency_hz,
        "speed_profile": config.operating.speed_profile,
        "bearing_frequencies_hz": _bearing_frequencies(config, config.sensor_bearing),
        "channels": channels,
        "wall_time_s": wall_time_s,
    }


def _bearing_frequencies(config: Any, number: int) -> dict[str, float]:
    """Fault frequencies of bearing ``number`` (1..4) at its shaft's speed at t = 0 [Hz]."""
    bearing = config.bearings[number - 1]
    freqs = bearing_frequencies(
        bearing.n_balls_per_row,
        bearing.ball_diameter_m,
        bearing.pitch_diameter_m,
        bearing.contact_angle_deg,
        config.shaft_speed_of_bearing_hz(number),
    )
    return {
        "shaft_hz": freqs.shaft_hz,
        "ftf_hz": freqs.ftf_hz,
        "bpfo_hz": freqs.bpfo_hz,
        "bpfi_hz": freqs.bpfi_hz,
        "bsf_hz": freqs.bsf_hz,
        "two_bsf_hz": freqs.two_bsf_hz,
    }
