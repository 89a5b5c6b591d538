"""The operator channel: protection-relevant requests (``reset``, ``safety.*`` changes) from the rig's own console.

A ROS domain authenticates nobody, so the rig takes these requests on a Unix-domain socket in the user's private run
directory (``/dev/shm/hydraulic_loading-UID``, 0700, the socket 0600): only processes of the rig's user on the rig's
machine can connect, and the kernel names the caller (``SO_PEERCRED``: pid, uid), which the record of every attempt
carries. One JSON request per connection, one JSON answer. No ROS here: the node shell hands requests to its
executor (``ros/node.py``).
"""

from __future__ import annotations

import contextlib
import json
import os
import socket
import stat
import struct
import threading
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

MAX_REQUEST = 64 * 1024


class OperatorError(RuntimeError):
    """The operator channel could not be opened or did not answer; the message says what to do."""


@dataclass(frozen=True)
class Caller:
    """Who sent a request, as the kernel tells it."""

    pid: int
    uid: int
    gid: int

    def __str__(self) -> str:
        return f"pid {self.pid} (uid {self.uid})"


def socket_path(node: str, domain: str | None = None) -> Path:
    """The channel of fully qualified ``node`` (e.g. ``/rig/impedance_controller``) in ROS domain ``domain``
    (default ``ROS_DOMAIN_ID``, else 0)."""
    from .private_dir import PrivateDirectoryError, private_directory

    dom = domain if domain is not None else os.environ.get("ROS_DOMAIN_ID", "0") or "0"
    try:
        return private_directory() / f"operator_d{dom}{node.replace('/', '_')}.sock"
    except PrivateDirectoryError as exc:
        raise OperatorError(str(exc)) from None


def _peer(conn: socket.socket) -> Caller:
    creds = conn.getsockopt(socket.SOL_SOCKET, socket.SO_PEERCRED, struct.calcsize("3i"))
    pid, uid, gid = struct.unpack("3i", creds)
    return Caller(pid, uid, gid)


class OperatorServer:
    """Serves ``handler(request, caller) -> answer`` on ``path`` (a thread; each connection one request)."""

    def __init__(self, path: Path, handler: Callable[[dict[str, Any], Caller], dict[str, Any]]) -> None:
        self.path = path
        self._handler = handler
        self._sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        if path.exists() or path.is_symlink():
            if not stat.S_ISSOCK(os.lstat(path).st_mode):
                raise OperatorError(f"{path} exists and is no socket: remove it")
            probe = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
            try:
                probe.connect(str(path))
            except OSError:  # a socket left by a node that died: take it over
                path.unlink()
            else:
                probe.close()
                raise OperatorError(f"another node serves {path}: a second rig with this node's name in this "
                                    "ROS_DOMAIN_ID (stop it, or choose another ROS_DOMAIN_ID)")
            finally:
                probe.close()
        old = os.umask(0o177)
        try:
            self._sock.bind(str(path))
        finally:
            os.umask(old)
        self._sock.listen(8)
        self._closed = threading.Event()
        self._thread = threading.Thread(target=self._serve, name="operator-channel", daemon=True)
        self._thread.start()

    def _serve(self) -> None:
        while not self._closed.is_set():
            try:
                conn, _ = self._sock.accept()
            except OSError:
                return
            with conn:
                conn.settimeout(5.0)
                try:
                    caller = _peer(conn)
                    request = _read_json(conn)
                    answer = self._handler(request, caller)
                except (OSError, ValueError) as exc:
                    answer = {"ok": False, "message": f"bad request: {exc}"}
                except Exception as exc:  # a handler's failure is an answer; the channel stays up
                    answer = {"ok": False, "message": f"{type(exc).__name__}: {exc}"}
                with contextlib.suppress(OSError):
                    conn.sendall((json.dumps(answer) + "\n").encode())

    def close(self) -> None:
        self._closed.set()
        with contextlib.suppress(OSError):
            self._sock.shutdown(socket.SHUT_RDWR)
        self._sock.close()
        with contextlib.suppress(FileNotFoundError):
            self.path.unlink()


def _read_object(conn: socket.socket) -> Any:
    """One JSON line (at most MAX_REQUEST bytes) from ``conn``; None when nothing came."""
    buf = b""
    while not buf.endswith(b"\n"):
        chunk = conn.recv(4096)
        if not chunk:
            break
        buf += chunk
        if len(buf) > MAX_REQUEST:
            raise ValueError(f"longer than {MAX_REQUEST} bytes")
    return json.loads(buf.decode() or "null")


def _read_json(conn: socket.socket) -> dict[str, Any]:
    doc = _read_object(conn)
    if not isinstance(doc, dict) or not isinstance(doc.get("action"), str):
        raise ValueError("a request is a JSON object with an 'action'")
    return doc


def request(path: Path, payload: dict[str, Any], timeout: float = 30.0) -> dict[str, Any]:
    """Send one request on the channel at ``path``; its answer (``ok``, ``message``)."""
    with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as s:
        s.settimeout(timeout)
        try:
            s.connect(str(path))
        except OSError as exc:
            raise OperatorError(f"cannot reach the operator channel {path} ({exc.strerror or exc}): run this on the "
                                "rig's machine as the rig's user, in its ROS_DOMAIN_ID") from None
        s.sendall((json.dumps(payload) + "\n").encode())
        try:
            answer = _read_object(s)
        except TimeoutError:
            raise OperatorError(f"the node did not answer on {path} within {timeout:g} s") from None
        except ValueError:
            answer = None
    if not isinstance(answer, dict):
        raise OperatorError("the operator channel gave no answer")
    return answer
