"""One BLAS thread per process for the dense linear algebra of the evaluations.

The matrices are at most a few dozen rows, where threads gain nothing; but with several threads
the BLAS sums in another order, and a solve whose path depends on the last digits (an infeasible
problem's least-violating point, for one) then ends elsewhere on a machine with another number of
cores: ``C1 + (R | L1)`` (Table 2, 3 starts) came out at J 12.36 in this process and 9.67 on a
Dask worker, which has one thread. :func:`pin` gives every process the worker's setting.
"""
from __future__ import annotations


def pin() -> None:
    """Limit the BLAS libraries of numpy and scipy, loaded now if they were not, to one thread (called
    once, when :mod:`formulations.h2.lyapunov` is imported)."""
    import numpy  # noqa: F401 -- a limit applies to the libraries already loaded
    import scipy.linalg  # noqa: F401
    from threadpoolctl import threadpool_limits

    threadpool_limits(limits=1, user_api="blas")


__all__ = ["pin"]
