"""A plan's joint trajectory resampled to a controller's period, as CSV: t, q1..qn (rad).

    .venv/bin/python examples/export_csv.py [PLAN_OR_PATH] [PERIOD_S] [OUT.csv]

(default: plans paths/frame.json, 4 ms, results/q_4ms.csv). A plan file (results/plan.json)
is read as planned; a path is planned first. q is interpolated linearly between the plan's
1 ms samples.
"""

import sys
from pathlib import Path

import numpy as np

import redundant_plan as rp

source = Path(sys.argv[1] if len(sys.argv) > 1 else "paths/frame.json")
period = float(sys.argv[2]) if len(sys.argv) > 2 else 0.004
out = Path(sys.argv[3] if len(sys.argv) > 3 else "results/q_4ms.csv")
try:
    plan = rp.Plan.load(source)
except rp.InputError:
    plan = rp.plan(rp.Path.from_file(source))
t = np.arange(0.0, plan.t[-1] + 1e-12, period)
q = np.column_stack([np.interp(t, plan.t, plan.q[:, j]) for j in range(plan.joints)])
header = "t," + ",".join(f"q{j + 1}" for j in range(plan.joints))
out.parent.mkdir(parents=True, exist_ok=True)
np.savetxt(out, np.column_stack([t, q]), delimiter=",", header=header, comments="", fmt="%.9g")
print(f"{len(t)} rows every {period * 1e3:g} ms ({plan.hand_speed:.4f} m/s plan) written to {out}")
