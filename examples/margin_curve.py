"""The margin curve of a path: planned speed against the planning margin, and where the
simulated servo holds it (`validate`'s search), plotted when matplotlib is installed.

    .venv/bin/python examples/margin_curve.py [PATH] [RESOLUTION]

(default: paths/frame.json at a margin resolution of 0.02; `validate` uses 0.005).
"""

import sys

import redundant_plan as rp

path = rp.Path.from_file(sys.argv[1] if len(sys.argv) > 1 else "paths/frame.json")
resolution = float(sys.argv[2]) if len(sys.argv) > 2 else 0.02
v = rp.validate(path, resolution=resolution,
                progress=lambda event, x: event == "trial" and print(f"  margin {x:.3f} done"))
margins, speeds, passed = v.curve()
for m, s, p in zip(margins, speeds, passed):
    print(f"margin {m:.3f}: {s:.4f} m/s, {'passes' if p else 'fails'} the gate")
print(f"validated: {v.plan.hand_speed:.4f} m/s at margin {v.plan.margin:.3f}, "
      f"peak |tau|/tau_lim {v.run.peaks.max():.3f}")
try:
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(0)
plt.plot(margins, speeds, "o-")
plt.scatter(margins[passed], speeds[passed], color="green", zorder=3, label="passes the gate")
plt.xlabel("planning margin (fraction of tau_lim held back)")
plt.ylabel("constant hand speed [m/s]")
plt.legend()
plt.show()
