"""The exceptions the package raises: one per kind of cause, each carrying the Rust error's
variant name (``kind``) and its fields (where planning stopped, which limit of which joint)."""

from __future__ import annotations

from typing import Any


class RedundantPlanError(Exception):
    """Base of every error the package raises.

    ``kind`` is the Rust error's variant name (for example ``"Infeasible"``), ``file`` the file
    the error is about (or None); every other field of the variant is an attribute too."""

    def __init__(self, message: str, *, kind: str, file: str | None = None, **fields: Any):
        super().__init__(message)
        self.message = message
        self.kind = kind
        self.file = file
        self.fields = dict(fields)
        for name, value in fields.items():
            setattr(self, name, value)

    def __reduce__(self):
        # picklable (an error raised in a worker process reaches the parent whole)
        return (_rebuild, (type(self), self.message, self.kind, self.file, self.fields))


def _rebuild(cls, message, kind, file, fields):
    return cls(message, kind=kind, file=file, **fields)


class InputError(RedundantPlanError, ValueError):
    """An input (a path, a model, a plan, a setting) is malformed: the base of the four below,
    and itself for a file that is not the JSON its reader expects."""


class ModelError(InputError):
    """The model file cannot be read, or is not an arm with one redundant DOF."""


class PathError(InputError):
    """The hand path is malformed, out of reach, or a CAD drawing cannot be planned as drawn.

    ``s`` (m) and ``point`` (x, y; m) for a point out of reach, ``segment`` (from 1) for a
    malformed segment."""


class SettingError(InputError):
    """A planner or harness setting is out of range: ``name`` and ``value``."""


class PlanFileError(InputError):
    """A plan file is malformed or was edited after planning."""


class InfeasibleError(RedundantPlanError):
    """No motion keeps the limits at any speed down to ``speed`` (m/s).

    ``s`` (m) is where the deepest attempt stopped, ``stop`` why, ``limit`` what bound there
    ("torque", "velocity", "workspace" or None: optimal's empty viable set names none) and
    ``joints`` the joints it names (from 1): for a torque limit ``lower_joint`` sets the lower
    bound of the admissible Ra, ``upper_joint`` the upper one."""

    speed: float
    s: float
    stop: str
    limit: str | None
    joints: list[int]
    lower_joint: int | None
    upper_joint: int | None


class CheckError(RedundantPlanError):
    """A plan fails the independent check: ``what`` check, at ``sample`` (``t``, s), ``detail``."""

    what: str
    sample: int
    t: float
    detail: str


class FileError(RedundantPlanError, OSError):
    """A file cannot be read or written as asked (nothing was written): ``file``, ``reason``."""


class UnvalidatedError(RedundantPlanError):
    """No plan passes the harness's torque gate at margins up to ``margin``: ``reason``."""


class PlanningError(RedundantPlanError):
    """The arm's kinematics failed where the planner needed them (a singular configuration,
    inverse kinematics that did not converge, a value that is not finite)."""


class SimulationError(RedundantPlanError):
    """MuJoCo warned during a run (``warning``, at ``t`` s)."""
