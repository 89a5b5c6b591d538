"""Running the node graph (what ``ros2 launch`` would do here): isolated domain, children, supervision.

``run_graph`` starts the four nodes as separate processes (or one composed process), waits until
the graph is matched, lets the simulator run the scenario to its end, collects every sample of the
contract's topics, stops every child by PID (SIGINT, then SIGKILL after a timeout) and returns the
series. Any child dying early ends the run with an error naming it.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

NODES = ("impedance_controller", "rbf_observer", "position_controller", "bench_simulator")
DOMAIN_RANGE = range(40, 100)
MAX_DOMAIN_ID = 232  # Fast DDS: the port of a higher ID overflows (ROS 2 docs, "The ROS_DOMAIN_ID")
ROOT = Path(__file__).resolve().parents[2]  # the source tree (config/, the package on PYTHONPATH)


class GraphError(RuntimeError):
    """The node graph could not run (a child died, timed out, ...); the message names the culprit."""


def lock_directory() -> Path:
    """The domain locks' directory (``private_directory``: this user's only, not a link)."""
    from ..private_dir import PrivateDirectoryError, private_directory

    try:
        return private_directory()
    except PrivateDirectoryError as exc:
        raise GraphError(str(exc)) from None


@contextlib.contextmanager
def reserved_domain(preferred: int | None = None) -> Iterator[int]:
    """An exclusive ROS_DOMAIN_ID for this run (a lock file per ID), released at exit."""
    if preferred is not None and not 0 <= preferred <= MAX_DOMAIN_ID:
        raise GraphError(f"ROS_DOMAIN_ID {preferred} is outside 0-{MAX_DOMAIN_ID} (the range Fast DDS accepts; "
                         "0-101 is safe on every OS)")
    ids = [preferred] if preferred is not None else list(DOMAIN_RANGE)
    start = os.getpid() % len(ids)
    locks = lock_directory()
    for i in range(len(ids)):
        dom = ids[(start + i) % len(ids)]
        try:  # never follows a link, never truncates: a planted symlink is not written through
            fd = os.open(locks / f"domain_{dom}.lock", os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC, 0o600)
        except OSError:
            continue
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(fd)
            continue
        try:
            yield dom
        finally:
            fcntl.flock(fd, fcntl.LOCK_UN)
            os.close(fd)
        return
    if preferred is not None:
        raise GraphError(f"ROS_DOMAIN_ID {preferred} is busy: another run of this package holds it; choose another "
                         "--domain-id or leave it out (a free one in 40-99 is picked)")
    raise GraphError("no free ROS_DOMAIN_ID in 40-99: too many concurrent runs")


def ros_env(domain: int) -> dict[str, str]:
    """Environment of a run: its own domain; discovery on localhost unless the user set otherwise."""
    env = dict(os.environ)
    env["ROS_DOMAIN_ID"] = str(domain)
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    profile = ROOT / "config" / "fastdds_localhost.xml"
    if profile.is_file():
        env.setdefault("FASTRTPS_DEFAULT_PROFILES_FILE", str(profile))
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(ROOT), env.get("PYTHONPATH", "")) if p)
    env.setdefault("PYTHONUNBUFFERED", "1")
    return env


RECORDING_CHILDREN = ("bag_recorder", "composed")  # children that finalise a bag after SIGINT


def die_with_parent() -> None:
    """In a child before exec: SIGTERM when the run tool dies, even by SIGKILL (PR_SET_PDEATHSIG), so no orphan
    keeps the run's domain busy or writes into the next run's bag."""
    import ctypes

    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)


def cpu_seconds(pid: int) -> float:
    """User + system CPU time of ``pid`` (Linux /proc; 0 when it is gone)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


@dataclass
class Child:
    name: str
    proc: subprocess.Popen
    log: Path


@dataclass
class GraphRun:
    """Children of one run and how they ended."""

    children: list[Child] = field(default_factory=list)
    exit_codes: dict[str, int | None] = field(default_factory=dict)

    def stop(self, timeout: float = 5.0, progress: Callable[[str], None] | None = None) -> None:
        """SIGINT every child, SIGKILL what is still there after ``timeout``; reap all. A child that writes a bag
        (the recorder, or the composed process with it) is not killed while it works: it finalises as long as its
        CPU time advances, and is killed only after ``timeout`` without progress."""
        for c in self.children:
            if c.proc.poll() is None:
                with contextlib.suppress(ProcessLookupError):
                    c.proc.send_signal(signal.SIGINT)
        deadline = time.monotonic() + timeout
        for c in self.children:
            if c.name in RECORDING_CHILDREN:
                self._wait_while_busy(c, timeout, progress)
            try:
                c.proc.wait(max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                with contextlib.suppress(ProcessLookupError):
                    c.proc.kill()
                c.proc.wait()
            self.exit_codes[c.name] = c.proc.returncode

    @staticmethod
    def _wait_while_busy(c: Child, idle: float, progress: Callable[[str], None] | None) -> None:
        """Wait for ``c`` while its CPU time advances (a recorder finalising a long run's bag)."""
        started = time.monotonic()
        last_cpu, last_change = cpu_seconds(c.proc.pid), time.monotonic()
        while c.proc.poll() is None and time.monotonic() - last_change < idle:
            time.sleep(0.5)
            cpu = cpu_seconds(c.proc.pid)
            if cpu != last_cpu:
                last_cpu, last_change = cpu, time.monotonic()
            if progress is not None and time.monotonic() - started > 5.0:
                progress(f"{c.name}: finalising the bag ({time.monotonic() - started:.0f} s)")

    def dead(self) -> list[Child]:
        return [c for c in self.children if c.proc.poll() is not None]


def node_command(module: str, scenario: Path, overrides: Path | None, args: list[str] | None = None) -> list[str]:
    """A node's command line: its own ``args``, the scenario's params file, then the run's overrides file on top."""
    cmd = [sys.executable, "-m", f"hydraulic_loading.nodes.{module}", *(args or []), "--ros-args",
           "--params-file", str(scenario)]
    return cmd + (["--params-file", str(overrides)] if overrides is not None else [])


def write_overrides(params: dict[str, Any], directory: Path) -> Path | None:
    """The run's overrides as a params file for every node (``/**``), typed as rcl reads them back: the run
    tool hands the nodes its validated values without a per-value ``-p`` string round trip."""
    if not params:
        return None
    from ..paramsfile import params_yaml

    path = directory / "overrides.yaml"
    path.write_text(params_yaml("/**", params))
    return path


def start_graph(
    scenario: Path, params: dict[str, Any], env: dict[str, str], log_dir: Path, composed: bool,
    extra: list[tuple[str, list[str]]] | None = None, record_to: Path | None = None,
) -> GraphRun:
    """Start the nodes (and ``extra`` (name, argv) children) with ``params`` on the scenario (a params file
    written next to the logs); ``record_to`` (composed only): the bag recorder runs in the rig's process."""
    run = GraphRun()
    modules = ["composed"] if composed else list(NODES)
    overrides = write_overrides(params, log_dir)
    own = ["--record-to", str(record_to)] if composed and record_to is not None else None
    specs = [(m, node_command(m, scenario, overrides, own)) for m in modules] + list(extra or [])
    for name, cmd in specs:
        log = log_dir / f"{name}.log"
        fh = log.open("w")
        proc = subprocess.Popen(cmd, env=env, stdout=fh, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                preexec_fn=die_with_parent)
        fh.close()
        run.children.append(Child(name, proc, log))
    return run


def tail(path: Path, lines: int = 5) -> str:
    try:
        return "\n".join(path.read_text(errors="replace").strip().splitlines()[-lines:])
    except OSError:
        return ""


def supervise(
    run: GraphRun, spin_once: Callable[[], None], timeout: float, simulator: str,
    progress: Callable[[], None] | None = None,
) -> None:
    """Spin the caller's node until the simulator exits 0; a child dying otherwise raises GraphError."""
    deadline = time.monotonic() + timeout
    while True:
        spin_once()
        if progress:
            progress()
        for c in run.dead():
            code = c.proc.returncode
            if c.name == simulator and code == 0:
                return
            raise GraphError(f"{c.name} exited with code {code} before the run ended; its log ends:\n{tail(c.log)}")
        if time.monotonic() > deadline:
            raise GraphError(f"the run did not finish within {timeout:.0f} s (logs in {run.children[0].log.parent})")
