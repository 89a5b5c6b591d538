"""The offline runner's output in the recorder's bag format, so one analysis path serves both."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.rosbag2.enums import CompressionFormat, CompressionMode

from ..contract import CLOCK_PUBLISH_FREQUENCY, NAMED_VALUES, SERIES_TOPICS, topic
from ..jsonio import dumps
from .finalize import mark_distro, topic_qos
from .layout import TYPESTORE, FixedLayout
from .manifest import build_manifest, jsonable

BAG_NAME = "bag"


def flow_input(voltage: np.ndarray, load_pressure: np.ndarray, supply_pressure: float) -> np.ndarray:
    """U = u sqrt(P_s - sign(u) P_L) of the applied u (core.control.position.observer.load_flow_input, vectorised)."""
    arg = np.where(voltage >= 0.0, supply_pressure - load_pressure, supply_pressure + load_pressure)
    return np.where(arg > 0.0, voltage * np.sqrt(np.maximum(arg, 0.0)), 0.0)


def _topic_values(series: dict[str, np.ndarray], supply_pressure: float) -> dict[str, np.ndarray]:
    """Each series topic's values by row; ``supply_pressure``: the position controller's P_s (for U)."""
    s = series
    col = np.column_stack
    p_l = s["pressure_a"] - s["pressure_b"]
    return {
        "/rig/joint_states": col([s["measured_position"]]),
        "/rig/load_cell": col([s["force"]]),
        "/rig/pressure_a": col([s["pressure_a"]]),
        "/rig/pressure_b": col([s["pressure_b"]]),
        "/rig/ground_truth": col([s["position"], s["velocity"], s["acceleration"], s["load_pressure"],
                                  np.maximum(s["stiffness_true"] * (s["position"] - s["contact_position_true"]), 0.0),
                                  s["stiffness_true"], s["contact_position_true"]]),
        "/rig/force_reference": col([s["force_reference"]]),
        "/rig/position_command": col([s["raw_position_command"], s["feedforward_velocity"],
                                      s["feedforward_acceleration"], s["feedforward_jerk"],
                                      np.ones_like(s["raw_position_command"])]),
        "/rig/impedance_state": col([s["stiffness_estimate"], s["contact_position_estimate"], s["damping"],
                                     s["force_error"], s["force_error_rate"], s["reference_position"], s["in_contact"]]),
        "/rig/state_estimate": col([s["position_estimate"], s["velocity_estimate"], s["acceleration_estimate"]]),
        "/rig/valve_command": col([s["valve_voltage"], flow_input(s["valve_voltage"], p_l, supply_pressure),
                                   s["valve_saturated"], s["position_command"], s["velocity_command"], p_l]),
    }


def offline_manifest(result: Any) -> dict[str, Any]:
    flat = {k: jsonable(v) for k, v in result.config.flat().items()}
    return build_manifest(result.config.run.scenario, "offline", "offline", int(result.config.plant.seed),
                          {"offline_runner": flat})


def write_bag(result: Any, bag: Path) -> Path:
    """Write ``result``'s series as the contract's topics (plus /clock and the manifest) to ``bag``."""
    s = result.series
    period = result.config.run.control_period
    k = np.rint(s["time"] / period).astype(np.int64)
    ns = np.rint(k * period * 1e9).astype(np.int64)
    sec, nsec = ns // 1_000_000_000, ns % 1_000_000_000
    manifest = offline_manifest(result)
    w = Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP)
    w.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)  # zstd chunks: ~5x smaller
    w.set_custom_data("manifest", json.dumps(manifest, default=str))
    w.open()
    try:
        man = w.add_connection("/rig/run_manifest", "std_msgs/msg/String", typestore=TYPESTORE)
        msg = TYPESTORE.types["std_msgs/msg/String"](data=json.dumps(manifest, default=str))
        w.write(man, int(ns[0]) if ns.size else 0, TYPESTORE.serialize_cdr(msg, "std_msgs/msg/String"))
        clock = w.add_connection("/clock", "rosgraph_msgs/msg/Clock", typestore=TYPESTORE,
                                 offered_qos_profiles=topic_qos("/clock"))
        clock_raw = FixedLayout.probe("rosgraph_msgs/msg/Clock", 0).encode(sec, nsec, np.zeros((len(ns), 0)))
        # /clock at the simulator's rate, as the graph publishes it (a tick's first sample)
        ticks = ns // max(1, round(1e9 / CLOCK_PUBLISH_FREQUENCY))
        clock_at = np.ones(len(ns), dtype=bool)
        clock_at[1:] = ticks[1:] != ticks[:-1]
        values = _topic_values(s, result.config.nominal.supply_pressure)
        per_topic = []
        for name in SERIES_TOPICS:
            msgtype = topic(name).type
            names = NAMED_VALUES.get(name, ("piston",) if msgtype == "sensor_msgs/msg/JointState" else ())
            layout = FixedLayout.probe(msgtype, values[name].shape[1], names, topic(name).frame_id)
            conn = w.add_connection(name, msgtype, typestore=TYPESTORE, offered_qos_profiles=topic_qos(name))
            per_topic.append((conn, layout.encode(sec, nsec, values[name])))
        trips: dict[int, list[dict[str, Any]]] = {}
        for tr in result.extra.get("trips", []):
            trips.setdefault(int(round(tr["time"] / period)), []).append(tr)
        # as the graph: /diagnostics once a second of sim time and at each trip, the latched /rig/safety_status at
        # the start and at each trip
        diag = w.add_connection("/diagnostics", "diagnostic_msgs/msg/DiagnosticArray", typestore=TYPESTORE,
                                offered_qos_profiles=topic_qos("/diagnostics"))
        status = w.add_connection("/rig/safety_status", "diagnostic_msgs/msg/DiagnosticStatus", typestore=TYPESTORE,
                                  offered_qos_profiles=topic_qos("/rig/safety_status"))
        every = max(1, round(1.0 / period))
        latched: list[dict[str, Any]] = []
        procedure: dict[int, list[dict[str, Any]]] = {}
        for t_s, st in result.procedure_log:
            procedure.setdefault(int(round(t_s / period)), []).append(st)
        cycles: dict[int, list[tuple[Any, bytes]]] = {}  # row -> the cycle records written with it
        if result.cycle_log:  # a procedure's per-cycle records, at the times the controller published them
            rows = np.asarray(result.cycle_log, dtype=float)
            c_ns = np.rint(np.rint(rows[:, 0] / period) * period * 1e9).astype(np.int64)
            c_layout = FixedLayout.probe("sensor_msgs/msg/JointState", rows.shape[1] - 1, NAMED_VALUES["/rig/cycle_records"],
                                         topic("/rig/cycle_records").frame_id)
            c_conn = w.add_connection("/rig/cycle_records", "sensor_msgs/msg/JointState", typestore=TYPESTORE,
                                      offered_qos_profiles=topic_qos("/rig/cycle_records"))
            k0 = int(k[0]) if k.size else 0
            for t_ns, raw in zip(c_ns.tolist(), c_layout.encode(c_ns // 1_000_000_000, c_ns % 1_000_000_000, rows[:, 1:]),
                                 strict=True):
                cycles.setdefault(round(t_ns * 1e-9 / period) - k0, []).append((c_conn, raw))
        p_conn = None if not procedure else w.add_connection(
            "/rig/procedure_status", "diagnostic_msgs/msg/DiagnosticStatus", typestore=TYPESTORE,
            offered_qos_profiles=topic_qos("/rig/procedure_status"))
        write = w.write
        for i, t in enumerate(ns.tolist()):
            if clock_at[i]:
                write(clock, t, clock_raw[i])
            for conn, raws in per_topic:
                write(conn, t, raws[i])
            if i in trips:
                for tr in trips[i]:
                    write(diag, t, _trip_message(tr, t))
                latched.extend(trips[i])
            if i == 0 or i in trips:
                write(status, t, _status_message(latched, t))
            for conn, raw in cycles.get(i, ()):
                write(conn, t, raw)
            if p_conn is not None and i in procedure:
                for st in procedure[i]:
                    write(p_conn, t, _procedure_message(st))
            if i % every == 0 or i == len(ns) - 1:
                write(diag, t, _progress_message(int(k[i]), result.config.run.steps, t))
    finally:
        w.close()
    mark_distro(bag)
    return bag


def write_run(result: Any, out: Path) -> Path:
    """``out``/bag (rosbag2, MCAP) and ``out``/metrics.json; returns the bag path."""
    out.mkdir(parents=True, exist_ok=True)
    bag = write_bag(result, out / BAG_NAME)
    (out / "metrics.json").write_text(dumps(result.summary(), indent=1))
    return bag


def _stamp(t_ns: int) -> Any:
    return TYPESTORE.types["builtin_interfaces/msg/Time"](sec=t_ns // 1_000_000_000, nanosec=t_ns % 1_000_000_000)


def _status_message(trips: list[dict[str, Any]], t_ns: int) -> bytes:
    """The latched /rig/safety_status after ``trips``: the most severe action so far, as the supervisor latches it."""
    from ..core.params import SEVERITY

    t = TYPESTORE.types
    action = max((tr["action"] for tr in trips), key=lambda a: SEVERITY[a], default="none")
    level = {"none": 0, "indicate": 1}.get(action, 2)
    values = [t["diagnostic_msgs/msg/KeyValue"](key="action", value=action),
              t["diagnostic_msgs/msg/KeyValue"](key="trips", value=str(len(trips)))]
    msg = t["diagnostic_msgs/msg/DiagnosticStatus"](
        level=level, name="impedance_controller: safety", hardware_id="rig",
        message=f"{action}: {trips[-1]['message'] if trips else 'no trip'}", values=values)
    return bytes(TYPESTORE.serialize_cdr(msg, "diagnostic_msgs/msg/DiagnosticStatus"))


def _procedure_message(status: dict[str, Any]) -> bytes:
    """A procedure status as the impedance controller publishes it on /rig/procedure_status."""
    from ..core.control.procedure import status_fields

    t = TYPESTORE.types
    level, message, values = status_fields(status)
    msg = t["diagnostic_msgs/msg/DiagnosticStatus"](
        level=level, name="impedance_controller: procedure", hardware_id="rig", message=message,
        values=[t["diagnostic_msgs/msg/KeyValue"](key=a, value=b) for a, b in values])
    return bytes(TYPESTORE.serialize_cdr(msg, "diagnostic_msgs/msg/DiagnosticStatus"))


def _progress_message(k: int, steps: int, t_ns: int) -> bytes:
    """The runner's progress on /diagnostics, in the shape of the bench simulator's (pacing, step, steps_total)."""
    t = TYPESTORE.types
    kv = t["diagnostic_msgs/msg/KeyValue"]
    status = t["diagnostic_msgs/msg/DiagnosticStatus"](
        level=0, name="offline runner: pacing", message=f"offline: step {k}/{steps}", hardware_id="rig",
        values=[kv(key="pacing", value="offline"), kv(key="step", value=str(k)), kv(key="steps_total", value=str(steps))])
    msg = t["diagnostic_msgs/msg/DiagnosticArray"](header=t["std_msgs/msg/Header"](stamp=_stamp(t_ns), frame_id=""),
                                                  status=[status])
    return bytes(TYPESTORE.serialize_cdr(msg, "diagnostic_msgs/msg/DiagnosticArray"))


def _trip_message(trip: dict[str, Any], t_ns: int) -> bytes:
    """A safety trip as the DiagnosticArray the node graph publishes for it."""
    t = TYPESTORE.types
    level = b"\x01" if trip["action"] == "indicate" else b"\x02"
    status = t["diagnostic_msgs/msg/DiagnosticStatus"](
        level=level[0], name=f"safety: {trip['source']}", message=trip["message"], hardware_id="rig",
        values=[t["diagnostic_msgs/msg/KeyValue"](key=k, value=str(v)) for k, v in trip.items()],
    )
    stamp = t["builtin_interfaces/msg/Time"](sec=t_ns // 1_000_000_000, nanosec=t_ns % 1_000_000_000)
    msg = t["diagnostic_msgs/msg/DiagnosticArray"](header=t["std_msgs/msg/Header"](stamp=stamp, frame_id=""), status=[status])
    return bytes(TYPESTORE.serialize_cdr(msg, "diagnostic_msgs/msg/DiagnosticArray"))
