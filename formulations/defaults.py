"""The conventional suspension Z0 and its calibrated damper."""
from __future__ import annotations

#: c_pas fitted jointly with the noise intensity to the paper's nine Z0 numbers
#: (Tables 3-5, 10/20/30 m/s); the paper never states it. ``hmdv calibrate`` recomputes it.
DEFAULT_BASELINE_DAMPING_NS_PER_M = 860.6
