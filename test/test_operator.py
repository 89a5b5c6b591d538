"""The operator channel: a socket only the rig's user reaches, the caller named by the kernel, one answer each."""

from __future__ import annotations

import os
import socket
import stat
import threading

import pytest

from hydraulic_loading.operator import OperatorError, OperatorServer, request, socket_path


def test_a_request_reaches_the_handler_with_the_callers_pid_and_uid(tmp_path):
    seen = []

    def handler(req, caller):
        seen.append((req, caller))
        return {"ok": True, "message": f"did {req['action']}"}

    server = OperatorServer(tmp_path / "op.sock", handler)
    try:
        assert request(server.path, {"action": "reset"}) == {"ok": True, "message": "did reset"}
        (req, caller), = seen
        assert req == {"action": "reset"} and caller.pid == os.getpid() and caller.uid == os.getuid()
        assert stat.S_IMODE(os.stat(server.path).st_mode) == 0o600  # the socket: its owner only
    finally:
        server.close()
    assert not server.path.exists()


def test_the_channel_lives_in_the_users_private_directory(monkeypatch):
    monkeypatch.setenv("ROS_DOMAIN_ID", "57")
    path = socket_path("/rig/impedance_controller")
    assert path.name == "operator_d57_rig_impedance_controller.sock"
    st = os.stat(path.parent)
    assert st.st_uid == os.getuid() and stat.S_IMODE(st.st_mode) == 0o700


def test_bad_requests_get_an_answer_and_the_server_goes_on(tmp_path):
    server = OperatorServer(tmp_path / "op.sock", lambda req, caller: {"ok": True, "message": "fine"})
    try:
        for raw in (b"not json\n", b"[1, 2]\n", b'{"no": "action"}\n', b"x" * 70_000):
            with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as s:
                s.connect(str(server.path))
                s.sendall(raw)
                s.shutdown(socket.SHUT_WR)
                answer = s.makefile().readline()
            assert '"ok": false' in answer and "bad request" in answer
        assert request(server.path, {"action": "reset"})["ok"]
    finally:
        server.close()


def test_a_dead_nodes_socket_is_taken_over_and_a_live_one_is_not(tmp_path):
    path = tmp_path / "op.sock"
    dead = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    dead.bind(str(path))
    dead.close()  # the file stays, nobody listens: a node that was killed
    server = OperatorServer(path, lambda req, caller: {"ok": True, "message": "new"})
    try:
        assert request(path, {"action": "x"})["message"] == "new"
        with pytest.raises(OperatorError, match="another node serves"):
            OperatorServer(path, lambda req, caller: {"ok": True, "message": "second"})
        assert request(path, {"action": "x"})["message"] == "new"
    finally:
        server.close()
    path.write_text("not a socket")
    with pytest.raises(OperatorError, match="no socket"):
        OperatorServer(path, lambda req, caller: {})


def test_no_channel_and_a_silent_node_are_clear_errors(tmp_path):
    with pytest.raises(OperatorError, match="rig's machine as the rig's user"):
        request(tmp_path / "none.sock", {"action": "reset"})
    gate = threading.Event()
    server = OperatorServer(tmp_path / "op.sock", lambda req, caller: (gate.wait(5.0), {"ok": True})[1])
    try:
        with pytest.raises(OperatorError, match="did not answer"):
            request(server.path, {"action": "reset"}, timeout=0.3)
    finally:
        gate.set()
        server.close()
