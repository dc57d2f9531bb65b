"""The fastest speed of every path in a folder for one arm, as a table.

    .venv/bin/python examples/batch.py [FOLDER] [MODEL]

(default: paths/ and models/arm3.xml; a path made for another arm is skipped).
"""

import sys
from pathlib import Path

import redundant_plan as rp

folder = Path(sys.argv[1] if len(sys.argv) > 1 else "paths")
robot = rp.Robot.from_file(sys.argv[2] if len(sys.argv) > 2 else "models/arm3.xml")
print(f"{'path':<16} {'speed m/s':>10} {'binds':>12}")
for file in sorted(folder.glob("*.json")):
    path = rp.Path.from_file(file)
    if Path(path.model).resolve() != Path(robot.file).resolve():
        continue
    try:
        plan = rp.plan(path, robot)
    except rp.InfeasibleError as e:
        print(f"{file.stem:<16} {'none':>10}   stopped at s = {e.s:.4f} m: {e.stop}")
        continue
    limit, joint, ratio = plan.binding
    print(f"{file.stem:<16} {plan.hand_speed:>10.4f} {limit + ' j' + str(joint):>12}")
