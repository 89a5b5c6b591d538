"""Whether the contract's graph is complete, as the bench simulator sees it before sample 0."""

from __future__ import annotations

from typing import Any

from ..contract import SERIES_TOPICS, topics


def contract_complete(node: Any, extra_subscribers: int) -> bool:
    """Every contract topic (but /diagnostics and the optional ones) has its publisher and its subscribers, and
    ``extra_subscribers`` more (recorders) on every series topic and on the node's own /clock (``node.p_clock``)."""
    ns = node.get_namespace().rstrip("/")
    for t in topics():
        if t.name == "/diagnostics" or t.optional:
            continue
        if t.name == "/clock":  # matched readers of the node's own /clock writer: the sim-time nodes and recorders
            if node.p_clock.get_subscription_count() < extra_subscribers:
                return False
            continue
        full = ns + "/" + node.relative(t.name) if t.name.startswith("/rig/") else t.name
        need = len(t.subscribers) + (extra_subscribers if t.name in SERIES_TOPICS else 0)
        if node.count_publishers(full) < 1 or node.count_subscribers(full) + node.in_process_subscribers(t.name) < need:
            return False
    return True


DRIVER_TOPICS = ("/rig/joint_states", "/rig/load_cell", "/rig/pressure_a", "/rig/pressure_b")


def controller_connected(node: Any) -> bool:
    """A controller takes every sensor topic and publishes the valve command (what a driver needs to start: the
    realtime controller's ``topics`` hardware, with none of the contract's other nodes)."""
    ns = node.get_namespace().rstrip("/")
    def full(name: str) -> str:
        return ns + "/" + node.relative(name)

    return node.count_publishers(full("/rig/valve_command")) >= 1 and all(
        node.count_subscribers(full(t)) >= 1 for t in DRIVER_TOPICS)


SHARED_TOPICS = ("/diagnostics", "/rig/recorder_status")  # many publishers by design (every recorder reports)


def foreign_publishers(node: Any) -> dict[str, list[str]]:
    """Contract topics with more than one publisher (another rig, or a stray node, in this ROS_DOMAIN_ID): each
    with the nodes that publish it."""
    ns = node.get_namespace().rstrip("/")
    out: dict[str, list[str]] = {}
    for t in topics():
        if t.name in SHARED_TOPICS:
            continue
        full = ns + "/" + node.relative(t.name) if t.name.startswith("/rig/") else t.name
        infos = node.get_publishers_info_by_topic(full)
        if len(infos) > 1:
            out[t.name] = sorted(f"{i.node_namespace.rstrip('/')}/{i.node_name}" for i in infos)
    return out


def foreign_report(node: Any) -> str | None:
    """The error to end a run with when the rig's topics have a second publisher (``foreign_publishers``), or None."""
    import os

    found = foreign_publishers(node)
    if not found:
        return None
    topic, nodes = next(iter(found.items()))
    return (f"another publisher on the rig's topics in ROS_DOMAIN_ID {os.environ.get('ROS_DOMAIN_ID', '0')}: {topic} "
            f"is published by {', '.join(nodes)} ({len(found)} topic(s) so); valve null, ending the run (use a "
            "ROS_DOMAIN_ID of its own for each rig)")


def missing_controllers(node: Any) -> list[str]:
    """Rig nodes that have left the graph (a crashed or killed process)."""
    present = {name for name, _ns in node.get_node_names_and_namespaces()}
    return [n for n in ("impedance_controller", "rbf_observer", "position_controller") if n not in present]
