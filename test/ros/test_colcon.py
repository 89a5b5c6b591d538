"""colcon build installs the executables under lib/hydraulic_loading; they start after sourcing."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from .helpers import ROOT, env_for

EXECUTABLES = ("bench_simulator", "rbf_observer", "position_controller", "impedance_controller", "hydraulic-loading")


@pytest.mark.skipif(shutil.which("colcon", path=str(Path(sys.executable).parent)) is None, reason="colcon not installed")
def test_colcon_install_runs_the_simulator(tmp_path, domain):
    colcon = str(Path(sys.executable).parent / "colcon")
    env = env_for(domain)
    env.pop("PYTHONPATH")
    build = subprocess.run(
        [colcon, "--log-base", str(tmp_path / "log"), "build", "--paths", str(ROOT),
         "--build-base", str(tmp_path / "build"), "--install-base", str(tmp_path / "install")],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300,
    )
    assert build.returncode == 0, build.stderr[-2000:]
    lib = tmp_path / "install" / "hydraulic_loading" / "lib" / "hydraulic_loading"
    for exe in EXECUTABLES:
        assert (lib / exe).is_file() and os.access(lib / exe, os.X_OK), exe
    share = tmp_path / "install" / "hydraulic_loading" / "share" / "hydraulic_loading"
    assert (share / "package.xml").is_file() and (share / "config" / "scenarios" / "constant_force.yaml").is_file()
    assert (share / "msg_defs" / "contract.yaml").is_file()
    script = (
        f"export AMENT_PREFIX_PATH={Path(sys.executable).parent.parent} && source {tmp_path}/install/setup.bash && "
        f"cd {tmp_path} && {lib}/bench_simulator --ros-args "
        f"--params-file {share}/config/scenarios/constant_force.yaml -p wait_for_graph:=false -p pacing:=realtime -p duration:=0.01"
    )
    run = subprocess.run(["bash", "-c", script], env=env, capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "run complete: 50 steps" in run.stdout + run.stderr
