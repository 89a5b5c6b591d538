"""`make lint` runs inside the suite (so CI runs it): ruff on the package, tests and benches; mypy on core/."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _tool(name: str) -> str:
    found = shutil.which(name, path=str(Path(sys.executable).parent)) or shutil.which(name)
    if found is None:
        pytest.fail(f"{name} is not installed: run `make venv` (requirements.txt lists it)")
    return found


def test_ruff_is_clean():
    p = subprocess.run([_tool("ruff"), "check", "hydraulic_loading", "test", "bench"], cwd=ROOT,
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout[-3000:]


@pytest.mark.slow
def test_mypy_on_the_core_is_clean():
    typed = ["hydraulic_loading/core", "hydraulic_loading/hardware", "hydraulic_loading/realtime"]
    p = subprocess.run([_tool("mypy"), *typed, "--ignore-missing-imports", "--no-incremental"],
                       cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout[-3000:]
