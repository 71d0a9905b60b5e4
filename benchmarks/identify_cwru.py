"""Identify the CWRU rig's housing and pedestal modes from its healthy record only.

    python benchmarks/identify_cwru.py

Reads ``cwru/normal_0_97.mat`` (48 kHz, drive-end and fan-end accelerometers, 0 hp) and
prints, per accelerometer, the mode in each band by the half-power method
(``gearsim.diagnostics.resonance``): the values and ranges that the ``cwru`` preset states
(``gearsim.config.presets``, docs/rigs.md). No fault record is read.
"""

from __future__ import annotations

import sys

from gearsim.diagnostics.resonance import identify_resonance
from gearsim.io.recordings import read_recording
from real_data import real_data_folder

BANDS_HZ = {"pedestal": (300.0, 1000.0), "housing": (3000.0, 6000.0)}


def main() -> int:
    folder = real_data_folder()
    path = None if folder is None else folder / "cwru" / "normal_0_97.mat"
    if path is None or not path.is_file():
        print("no cwru/normal_0_97.mat: set GEARSIM_REAL_DATA to the real-data folder")
        return 2
    print("mode      end  f [Hz] (range)           zeta [%] (range)     resolution [Hz]")
    for end in ("DE", "FE"):
        record = read_recording(path, channel=end, fs=48000.0)
        for mode, band in BANDS_HZ.items():
            r = identify_resonance(record.signal, 48000.0, band)
            print(
                f"{mode:<9} {end}   {r.frequency_hz:6.0f} ({r.frequency_range_hz[0]:.0f}-"
                f"{r.frequency_range_hz[1]:.0f})     {100 * r.damping_ratio:5.1f} "
                f"({100 * r.damping_range[0]:.1f}-{100 * r.damping_range[1]:.1f})"
                f"          {r.resolution_hz:.0f}"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
