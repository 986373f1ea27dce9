"""RMS responses as H2 norms: the refined numpy Lyapunov path (:mod:`.lyapunov`) and the
differentiable CasADi graph (:mod:`.graph`, imported on demand: it loads CasADi)."""
from formulations.h2.lyapunov import RMS, NotStable, evaluate

__all__ = ["RMS", "NotStable", "evaluate"]
