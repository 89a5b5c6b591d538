"""In-process delivery (ros.inprocess): FIFO order, no recursion, DDS only for subscribers outside the process."""

import pytest

from hydraulic_loading.ros.inprocess import InProcessBus, RigPublisher


def test_delivery_is_first_in_first_out_and_does_not_recurse():
    bus = InProcessBus(["/rig/a", "/rig/b"])
    seen, depth = [], [0]

    def on_a(msg):
        depth[0] += 1
        seen.append(("a", msg, depth[0]))
        if msg < 3:
            bus.publish("/rig/b", msg)  # published from a callback: queued, delivered after this one returns
            bus.publish("/rig/a", msg + 1)
        depth[0] -= 1

    bus.subscribe("/rig/a", on_a)
    bus.subscribe("/rig/b", lambda m: seen.append(("b", m, depth[0] + 1)))
    bus.publish("/rig/a", 0)
    assert [(k, m) for k, m, _ in seen] == [("a", 0), ("b", 0), ("a", 1), ("b", 1), ("a", 2), ("b", 2), ("a", 3)]
    assert max(d for _, _, d in seen) == 1  # every callback ran at depth 1: no recursion
    assert bus.deliveries == 7


def test_a_raising_callback_leaves_nothing_queued():
    bus = InProcessBus(["/rig/a"])
    got = []

    def boom(msg):
        bus.publish("/rig/a", "late")
        raise RuntimeError("callback failed")

    bus.subscribe("/rig/a", lambda m: got.append(m))
    bus.subscribe("/rig/a", boom)
    with pytest.raises(RuntimeError):
        bus.publish("/rig/a", "first")
    bus.subscribers["/rig/a"].pop()
    bus.publish("/rig/a", "next")
    assert got == ["first", "next"]  # the "late" message queued by the failed callback was dropped


class _FakeDDS:
    def __init__(self, matched):
        self.matched, self.sent = matched, []

    def get_subscription_count(self):
        return self.matched

    def publish(self, msg):
        self.sent.append(dict(msg))


@pytest.mark.parametrize("matched", [0, 1])
def test_dds_carries_a_message_only_to_subscribers_outside_the_process(matched):
    bus = InProcessBus(["/rig/a", "/rig/b"])
    dds = _FakeDDS(matched)
    pub = RigPublisher(dds, "/rig/a", bus)
    order = []
    bus.subscribe("/rig/a", lambda m: order.append(("in-process", dict(m))))
    for k in range(3):
        pub.publish({"k": k})
    assert pub.get_subscription_count() == matched + 1
    assert dds.sent == ([{"k": 0}, {"k": 1}, {"k": 2}] if matched else [])
    assert [m for _, m in order] == [{"k": 0}, {"k": 1}, {"k": 2}] and pub.overwritten == 0


def test_a_message_overwritten_during_its_own_delivery_is_counted_not_resent():
    """A subscriber that makes the publisher reuse its message object for the next ones: DDS, which sends after
    the cascade, gets the newest content once; the two overwritten before they could be sent are counted."""
    bus = InProcessBus(["/rig/a"])
    dds = _FakeDDS(1)
    pub = RigPublisher(dds, "/rig/a", bus)
    msg = {"k": 0}

    def step(m):
        if m["k"] < 2:
            m["k"] += 1
            pub.publish(m)

    bus.subscribe("/rig/a", step)
    pub.publish(msg)
    assert dds.sent == [{"k": 2}] and pub.overwritten == 2


def test_dds_sends_wait_for_the_whole_in_process_cascade():
    """Sample -> command -> valve in-process: the valve is computed before anything goes out of the process, and
    then everything goes out in the order published."""
    bus = InProcessBus(["/rig/sample", "/rig/command", "/rig/valve"])
    events = []

    class Tap(_FakeDDS):
        def __init__(self, name):
            super().__init__(1)
            self.name = name

        def publish(self, msg):
            events.append(("dds", self.name))

    pubs = {n: RigPublisher(Tap(n), f"/rig/{n}", bus) for n in ("sample", "command", "valve")}
    bus.subscribe("/rig/sample", lambda m: pubs["command"].publish({}))
    bus.subscribe("/rig/command", lambda m: pubs["valve"].publish({}))
    bus.subscribe("/rig/valve", lambda m: events.append(("in-process", "valve")))
    pubs["sample"].publish({})
    assert events == [("in-process", "valve"), ("dds", "sample"), ("dds", "command"), ("dds", "valve")]
