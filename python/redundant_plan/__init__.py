"""Plan the fastest constant-hand-speed motion of a redundant arm along a hand path, check it
independently against MuJoCo, and run it in the MuJoCo harness.

    >>> import redundant_plan as rp
    >>> path = rp.Path.from_file("paths/frame.json")
    >>> plan = rp.plan(path)                  # optimal, margin 0.1, the path's own model
    >>> plan.hand_speed, plan.tau.shape       # m/s; (samples, joints) N m
    >>> run = rp.simulate(plan)
    >>> run.passed, run.peaks                 # the gate; peak |tau| / tau_lim per joint

Units are SI (m, s, rad, N m); every per-sample table is a float64 numpy array with one row
per sample."""

from ._native import Path, Plan, Robot, Run, Validated, plan, simulate, validate
from .errors import (
    CheckError,
    InfeasibleError,
    InputError,
    ModelError,
    FileError,
    PathError,
    PlanFileError,
    PlanningError,
    RedundantPlanError,
    SettingError,
    SimulationError,
    UnvalidatedError,
)

__all__ = [
    "Path",
    "Plan",
    "Robot",
    "Run",
    "Validated",
    "plan",
    "simulate",
    "validate",
    "RedundantPlanError",
    "InputError",
    "ModelError",
    "PathError",
    "SettingError",
    "PlanFileError",
    "InfeasibleError",
    "CheckError",
    "FileError",
    "UnvalidatedError",
    "PlanningError",
    "SimulationError",
]
