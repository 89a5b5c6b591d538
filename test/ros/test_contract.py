"""msg_defs/contract.yaml against the code: every node publishes and subscribes exactly what it says."""

from __future__ import annotations

import pytest
import rclpy

from hydraulic_loading.contract import NAMED_VALUES, load_contract, published_by, subscribed_by, topics

NODE_CLASSES = {
    "bench_simulator": ("hydraulic_loading.nodes.bench_simulator", "BenchSimulator"),
    "impedance_controller": ("hydraulic_loading.nodes.impedance_controller", "ImpedanceControllerNode"),
    "rbf_observer": ("hydraulic_loading.nodes.rbf_observer", "RBFObserverNode"),
    "position_controller": ("hydraulic_loading.nodes.position_controller", "PositionControllerNode"),
}
INFRA = {"/parameter_events", "/rosout", "/diagnostics"}  # shared by convention: every node may publish diagnostics


@pytest.fixture(scope="module")
def ros():
    rclpy.init(args=[])
    yield
    rclpy.try_shutdown()


def _norm(types: list[str]) -> set[str]:
    return set(types)


@pytest.mark.parametrize("node_name", sorted(NODE_CLASSES))
def test_node_matches_contract(ros, node_name):
    import importlib

    mod, cls = NODE_CLASSES[node_name]
    node = getattr(importlib.import_module(mod), cls)()
    try:
        pubs = {n: _norm(t) for n, t in node.get_publisher_names_and_types_by_node(node_name, "/rig") if n not in INFRA}
        subs = {n: _norm(t) for n, t in node.get_subscriber_names_and_types_by_node(node_name, "/rig") if n not in INFRA}
    finally:
        node.destroy_node()
    assert pubs == {t.name: {t.type} for t in published_by(node_name) if t.name not in INFRA}
    assert subs == {t.name: {t.type} for t in subscribed_by(node_name) if t.name not in INFRA}


def test_contract_is_complete_and_consistent():
    doc = load_contract()
    names = [t.name for t in topics()]
    assert len(names) == len(set(names))
    for t in topics():
        assert t.qos in doc["qos"], t.name
        assert t.publisher in (*NODE_CLASSES, "bag_recorder"), t.name
        assert set(t.subscribers) <= set(NODE_CLASSES), t.name
        assert t.name.startswith("/rig/") or t.name in ("/clock", "/diagnostics")
        assert any("header" in f or f in ("clock", "status", "level") for f in t.fields), t.name
    for topic_name, value_names in NAMED_VALUES.items():
        text = " ".join(next(t for t in topics() if t.name == topic_name).fields.values())
        for v in value_names:
            assert v in text, f"{topic_name}: named value {v} is not documented in the contract"


def test_clock_ticks_at_the_publish_frequency():
    from hydraulic_loading.contract import clock_tick, sample_stamp_ns

    def published(n: int, period: float, frequency: float, resend: set[int] = frozenset()) -> list[int]:
        out, last = [], -1
        for k in range(n):
            for _ in range(2 if k in resend else 1):
                tick = clock_tick(sample_stamp_ns(k, period), frequency, last)
                if tick != last:
                    last = tick
                    out.append(k)
        return out

    assert published(20, 2e-4, 1000.0) == [0, 5, 10, 15]  # 1 kHz of sim time at 0.2 ms: every 5th sample
    assert published(20, 2e-4, 1000.0, resend={5, 6}) == [0, 5, 10, 15]  # a resent sample is no new tick
    assert published(4, 2e-3, 1000.0) == [0, 1, 2, 3]  # slower samples than the rate: every sample
    assert published(4, 2e-4, 0.0, resend={2}) == [0, 1, 2, 2, 3]  # 0: every sample, resends too
    assert published(8, 1e-4, 3000.0) == [0, 4, 7]  # 333 333 ns ticks: the first samples at or after each
