import sys
from pathlib import Path

# the exact reference is a test utility, imported by name from the tests
sys.path.insert(0, str(Path(__file__).parent))


def pytest_collection_modifyitems(config, items):
    """Under ``pytest -n 2 --dist loadgroup`` (``make test``) the tests that start Dask run one after
    another on one worker: two clusters of two worker processes at once would oversubscribe 2 cores
    and turn their timeouts into failures. The other tests of a module with a module-scoped fixture
    (a small run that many tests read) stay on one worker too, so the fixture is computed once, not
    once per worker."""
    import pytest

    for item in items:
        if item.get_closest_marker("dask") is not None:
            item.add_marker(pytest.mark.xdist_group("dask"))
        elif _uses_a_module_fixture(item):
            item.add_marker(pytest.mark.xdist_group(item.module.__name__))


def _uses_a_module_fixture(item) -> bool:
    info = getattr(item, "_fixtureinfo", None)
    return info is not None and any(d.scope == "module" for defs in info.name2fixturedefs.values() for d in defs)
