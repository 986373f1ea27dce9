import sys
from pathlib import Path

# the exact reference is a test utility, imported by name from the tests
sys.path.insert(0, str(Path(__file__).parent))


def pytest_collection_modifyitems(config, items):
    """Under ``pytest -n 2 --dist loadgroup`` (``make test``) the tests that start Dask run one after
    another on one worker: two clusters of two worker processes at once would oversubscribe 2 cores
    and turn their timeouts into failures."""
    import pytest

    for item in items:
        if item.get_closest_marker("dask") is not None:
            item.add_marker(pytest.mark.xdist_group("dask"))
