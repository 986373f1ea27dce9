"""One BLAS thread per process (formulations.threads): the Dask workers' setting, so that a solve's
path does not depend on the machine's number of cores (the comparison itself: test_atlas_dask.py)."""
from threadpoolctl import threadpool_info


def test_the_evaluations_leave_every_blas_library_at_one_thread():
    import formulations.h2.lyapunov  # noqa: F401 -- pins on import

    blas = [i for i in threadpool_info() if i["user_api"] == "blas"]
    assert blas and all(i["num_threads"] == 1 for i in blas), blas
