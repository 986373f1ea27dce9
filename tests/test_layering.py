"""The layering of the packages, checked over every file: formulations and solvers import neither
each other nor studies (at module level or inside functions)."""
import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FORBIDDEN = {"formulations": {"solvers", "studies"}, "solvers": {"formulations", "studies"}}


def imported_packages(path: Path) -> set[str]:
    """Top-level package of every absolute import in ``path``, wherever the import stands."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            out.add(node.module.split(".")[0])
    return out


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_no_file_imports_a_forbidden_layer(package):
    files = sorted((ROOT / package).rglob("*.py"))
    assert len(files) > 5, "the package was not found"
    offenders = {str(p.relative_to(ROOT)): sorted(imported_packages(p) & FORBIDDEN[package]) for p in files}
    assert {k: v for k, v in offenders.items() if v} == {}


def test_the_checker_sees_imports_inside_functions(tmp_path):
    f = tmp_path / "m.py"
    f.write_text("def g():\n    from studies.cli import main\n    import solvers.result\n")
    assert imported_packages(f) == {"studies", "solvers"}
