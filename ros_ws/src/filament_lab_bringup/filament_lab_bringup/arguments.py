"""What every launch file of filament_lab_bringup does with its arguments.

``ros2 launch`` keeps an argument it was given but that the file never declared
(``kappa:=3.0`` on a launch without a ``kappa``) and the run goes on at the default: a bag
that looks like the asked-for run. :func:`refuse_undeclared` makes such an argument stop the
launch with one line naming it and the nearest declared one. :func:`sim_overrides` turns the
simulator's launch arguments people set (κ, N, N_t, seed) into sim_node parameters, only
those given.
"""

from __future__ import annotations

import difflib
from typing import Any

from launch.actions import DeclareLaunchArgument, OpaqueFunction

__all__ = ["SIM_ARGUMENTS", "UndeclaredArgument", "checked", "refuse_undeclared",
           "sim_arguments", "sim_overrides"]

#: sim_node parameters a launch takes as arguments (empty: the preset's YAML decides).
SIM_ARGUMENTS = {"kappa": "bending stiffness κ (kT)", "n_beads": "filament beads N",
                 "n_tracers": "tracers N_t", "seed": "random seed of the start and the noise",
                 "f_p": "active force f_p (kT/σ)", "arena_diameter": "arena diameter D (σ)"}


class UndeclaredArgument(RuntimeError):
    """A launch argument the file does not declare."""


def refuse_undeclared(entities: list[Any]) -> OpaqueFunction:
    """An action that stops the launch when it was given an argument not declared among
    ``entities``.

    Raises (when the launch runs):
        UndeclaredArgument: One line with the argument and the nearest declared name.
    """
    declared = sorted(e.name for e in entities if isinstance(e, DeclareLaunchArgument))

    def check(context: Any) -> list[Any]:
        unknown = sorted(set(context.launch_configurations) - set(declared))
        if unknown:
            near = difflib.get_close_matches(unknown[0], declared, n=1, cutoff=0.5)
            hint = f"did you mean '{near[0]}'?" if near else "it takes " + ", ".join(declared)
            raise UndeclaredArgument(f"this launch file has no argument '{unknown[0]}'; {hint}")
        return []

    return OpaqueFunction(function=check)


def checked(entities: list[Any]) -> list[Any]:
    """``entities`` with :func:`refuse_undeclared` right after their last declaration, so the
    check runs before any node starts."""
    last = max(i for i, e in enumerate(entities) if isinstance(e, DeclareLaunchArgument))
    return [*entities[:last + 1], refuse_undeclared(entities), *entities[last + 1:]]


def sim_arguments() -> list[DeclareLaunchArgument]:
    """The launch arguments of :data:`SIM_ARGUMENTS`, each empty by default."""
    return [DeclareLaunchArgument(name, default_value="",
                                  description=f"{text}; empty: the preset's value")
            for name, text in SIM_ARGUMENTS.items()]


def sim_overrides(context: Any) -> dict[str, Any]:
    """The :data:`SIM_ARGUMENTS` given a value, as sim_node parameters, each read as YAML as
    launch_ros reads a substitution (``3.0`` a real, ``18`` a whole number); sim_node checks
    them as it checks ``-p``."""
    import yaml

    given = {name: context.launch_configurations.get(name, "") for name in SIM_ARGUMENTS}
    return {name: yaml.safe_load(value) for name, value in given.items() if value != ""}
