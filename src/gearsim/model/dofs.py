"""The named map of a machine's degrees of freedom (34 on the paper's UNSW gearbox).

The order: every station's rotation (shaft by shaft, along each chain), every body's x and
y, then per bearing b its shaft station's x and y, its pedestal's x and y and its housing's
sprung mass y (``x_shaft<b>``, ``y_shaft<b>``, ``x_pedestal<b>``, ``y_pedestal<b>``,
``y_casing<b>``), and ``x_casing<b>`` where the housing also has a horizontal resonance.

Rotational DOF are deviations from the nominal rigid-body rotation, each measured positive
in its own shaft's direction of rotation [rad]. Translational DOF are displacements from the
unloaded position [m]; y is vertical and is the gears' line of action, x horizontal.
"""

from __future__ import annotations

from dataclasses import dataclass

from gearsim.config.gearbox import GearConfig, RigConfig, unsw_machine
from gearsim.config.machine import MachineConfig

__all__ = ["DOF_MAP", "DofMap", "machine_dof_map"]

_PER_BEARING = ("x_shaft", "y_shaft", "x_pedestal", "y_pedestal", "y_casing")


@dataclass(frozen=True)
class DofMap:
    """Names and indices of the DOF.

    Attributes
    ----------
    names : tuple of str
        The names in state order; per-bearing names end with the bearing number 1...
    """

    names: tuple[str, ...]

    @property
    def n(self) -> int:
        """Number of DOF."""
        return len(self.names)

    def index(self, name: str) -> int:
        """Index of a DOF by name, e.g. ``'y_casing2'``."""
        try:
            return self.names.index(name)
        except ValueError:
            raise KeyError(f"unknown DOF {name!r}; known: {', '.join(self.names)}") from None

    def bearing(self, bearing: int, quantity: str) -> int:
        """Index of a per-bearing DOF: ``quantity`` in x_shaft, y_shaft, x_pedestal,
        y_pedestal, y_casing; ``bearing`` 1.."""
        return self.index(f"{quantity}{bearing}")

    @property
    def rotational(self) -> tuple[int, ...]:
        """Indices of the rotational DOF."""
        return tuple(i for i, n in enumerate(self.names) if n.startswith("theta_"))

    @property
    def vertical(self) -> tuple[int, ...]:
        """Indices of the vertical (y) DOF, on which gravity acts."""
        return tuple(i for i, n in enumerate(self.names) if n.startswith("y_"))


def machine_dof_map(machine: MachineConfig, horizontal_housings: tuple[int, ...] = ()) -> DofMap:
    """The DOF of ``machine``, in the order of the module's docstring; each bearing of
    ``horizontal_housings`` (numbers 1..) adds ``x_casing<b>`` after its ``y_casing<b>``."""
    names = [f"theta_{st.name}" for shaft in machine.shafts for st in shaft.stations]
    names += [f"{axis}_{body.station}" for body in machine.bodies for axis in ("x", "y")]
    for b in range(1, len(machine.bearings) + 1):
        names += [f"{q}{b}" for q in _PER_BEARING]
        if b in horizontal_housings:
            names.append(f"x_casing{b}")
    return DofMap(tuple(names))


#: The 34 DOF of the UNSW gearbox (``gearsim.config.gearbox.unsw_machine``).
DOF_MAP: DofMap = machine_dof_map(unsw_machine(RigConfig(), GearConfig()))
