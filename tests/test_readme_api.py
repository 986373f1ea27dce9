"""Every ```python block of the README's "Python API" section runs, each in a fresh namespace and
an empty working directory, so that the examples cannot go stale.

A block that calls ``run_atlas`` starts a local Dask cluster: it is marked ``dask`` and ``slow``;
one that computes Pareto fronts (``run_fronts``) takes about 5 s: ``slow``.
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"
SECTION = "## Python API"
#: the examples the section promises (evaluate, optimise + re-check, positive-real, Pareto, atlas)
N_EXAMPLES = 5


def api_blocks(text: str) -> list[str]:
    """The ```python blocks between the section heading and the next ``## `` heading."""
    start = text.index(SECTION + "\n")
    rest = text[start + len(SECTION):]
    end = re.search(r"^## ", rest, flags=re.M)
    body = rest[:end.start()] if end else rest
    return re.findall(r"^```python\n(.*?)^```$", body, flags=re.M | re.S)


def _params():
    out = []
    for i, code in enumerate(api_blocks(README.read_text())):
        # run_bound (issue 11) runs its starts on Dask as the atlas does
        marks = [pytest.mark.dask, pytest.mark.slow] if "run_atlas(" in code or "run_bound(" in code else \
            [pytest.mark.slow] if "run_fronts(" in code else []
        out.append(pytest.param(code, id=f"example{i + 1}", marks=marks))
    return out


def test_the_section_has_its_examples():
    assert len(api_blocks(README.read_text())) == N_EXAMPLES


@pytest.mark.parametrize("code", _params())
def test_readme_example_runs(code, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    exec(compile(code, f"README.md ({SECTION})", "exec"), {"__name__": "__readme__"})
    if "plot_fronts(" in code:
        assert (tmp_path / "pareto_z7.png").stat().st_size > 0
    if "run_atlas(" in code:
        assert (tmp_path / "atlas_small" / "atlas.md").exists()


def test_extraction_stops_at_the_next_section():
    text = "## Python API\n\n```python\na = 1\n```\n\n## Next\n\n```python\nb = 2\n```\n"
    assert api_blocks(text) == ["a = 1\n"]
