"""Accuracy sweep beyond the test suite: ``python tests/sweep_accuracy.py SEED N``.

Draws N log-uniform points over the element box, cycling through Z1..Z9, and compares the
numpy H2 path with the exact rational reference. Prints every point outside tolerance and a
summary line. Not collected by pytest (it takes about 0.7 s per point).
"""
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from formulations.h2.exact import exact_rms  # noqa: E402

from formulations.h2.lyapunov import NotStable, evaluate  # noqa: E402
from formulations.paper.presets import PRESETS, resolve  # noqa: E402
from formulations.model.quartercar import QuarterCar  # noqa: E402
from formulations.model.road import Road  # noqa: E402

UPPER = {"L": 0.8, "C": 0.8, "R": 1000.0}


def main(seed: int, n: int) -> None:
    rng = np.random.default_rng(seed)
    worst, bad, not_stable, t0 = (0.0, None), 0, 0, time.time()
    for i in range(n):
        name = sorted(PRESETS)[i % 9]
        net = resolve(name)
        v = {k: 10 ** rng.uniform(-9, np.log10(UPPER[k[0]])) for k in net.names}
        ex = exact_rms(net, v, q=0.5, with_damping=True)
        try:
            ours = evaluate(QuarterCar(net), v, Road(noise_intensity=0.5)).to_dict()
        except NotStable:
            ours = None
        undamped = ex is not None and (ex["BA"] > 1e4 or ex["min_damping_ratio"] < 1e-5)
        if ex is None or ours is None:
            not_stable += ours is None
            if (ex is None) != (ours is None) and not undamped:
                bad += 1
                print("verdicts differ", name, v, ex)
            continue
        err = max(abs(ours[k] - ex[k]) / ex[k] for k in ours)
        if err > (1e-3 if undamped else 1e-6):
            bad += 1
            print("error", err, name, v)
        if not undamped and err > worst[0]:
            worst = (err, name)
    print(f"N {n} worst {worst} outside tolerance {bad} not stable {not_stable} time {time.time() - t0:.0f} s")


if __name__ == "__main__":
    main(int(sys.argv[1]), int(sys.argv[2]))
