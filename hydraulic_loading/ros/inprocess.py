"""In-process delivery between nodes composed in one process (what rclcpp's intra-process communication does).

Nodes composed in one process hand each message of the contract to their subscribers in the same process
directly: the same message object, in the order published. The queue is first-in first-out and drained by the
outermost publish, so a callback that publishes does not recurse, and every delivery of a message happens
before anything published later. DDS carries a message only while a subscriber outside the process is
matched (a recorder, a tool, a node started elsewhere), and only once the whole in-process cascade is over: what
goes out of the process never delays the control path (measured at 1 kHz realtime with the run tool's collector
outside: loop latency p50 0.42-0.50 -> 0.37-0.40 ms, p99 1.02-1.24 -> 0.75-0.90 ms, 3 runs each). A subscription to a
topic whose publisher is in the process makes no DDS subscription (it would get every message twice); the
simulator's graph check counts both kinds,
while a DDS tool (``ros2 topic info``) sees only the subscribers outside the process. The simulator takes the
valve command in-process too, but steps on it from a task of the executor (``create_task``), not inside the
delivery: every step then starts from the executor, which serves parameter services, timers and DDS callbacks
between steps (stepping inside the delivery starved ``param`` calls; measured).

Active only when the process declares which of the contract's publishers it holds (``activate``, done by the
composed executable before it builds the nodes); a node started on its own uses DDS for everything.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterable
from typing import Any


class InProcessBus:
    """Subscribers by canonical topic name (``/rig/joint_states``); ``publish`` queues and drains."""

    def __init__(self, published: Iterable[str]) -> None:
        self.published = frozenset(published)  # the topics with their publisher in this process
        self.subscribers: dict[str, list[Callable[[Any], None]]] = {}
        self.deliveries = 0
        self._queue: deque[tuple[Callable[[Any], None], Any]] = deque()
        self._outbox: deque[Callable[[], None]] = deque()  # sends out of the process, after the cascade
        self._draining = False

    def local(self, topic: str) -> bool:
        return topic in self.published

    def subscribe(self, topic: str, callback: Callable[[Any], None]) -> None:
        self.subscribers.setdefault(topic, []).append(callback)

    def count(self, topic: str) -> int:
        """In-process subscribers of ``topic`` (they do not show in the DDS graph)."""
        return len(self.subscribers.get(topic, ()))

    def publish(self, topic: str, msg: Any, send: Callable[[], None] | None = None) -> None:
        """Deliver ``msg`` to the in-process subscribers of ``topic``; ``send`` (its way out of the process) runs
        once the cascade this publish belongs to is over, in the order published."""
        queue = self._queue
        for cb in self.subscribers.get(topic, ()):
            queue.append((cb, msg))
        if send is not None:
            self._outbox.append(send)
        if self._draining:
            return
        self._draining = True
        try:
            while queue:
                cb, m = queue.popleft()
                self.deliveries += 1
                cb(m)
            outbox = self._outbox
            while outbox:  # a DDS send calls nothing back in-process (DDS callbacks come from the executor)
                outbox.popleft()()
        except BaseException:
            queue.clear()  # a callback raised: nothing stale is delivered or sent later
            self._outbox.clear()
            raise
        finally:
            self._draining = False


class RigPublisher:
    """A DDS publisher plus the in-process subscribers of its topic: ``publish(msg)`` delivers in the process
    first (the control path: the next stage runs at once), then, when the cascade is over, sends to DDS while a
    subscriber outside the process is matched. Publishers reuse their message object, so if the cascade published
    on this publisher again, the object holds the newer message by then; the older one is not sent with the newer
    content but counted in ``overwritten`` (the rig's graph publishes each topic once a step and a step's cascade
    does not re-enter a publisher: tested to stay 0)."""

    __slots__ = ("bus", "dds", "overwritten", "sequence", "topic")

    def __init__(self, dds: Any, topic: str, bus: InProcessBus) -> None:
        self.dds = dds
        self.topic = topic
        self.bus = bus
        self.sequence = 0
        self.overwritten = 0

    def publish(self, msg: Any) -> None:
        self.sequence += 1
        mine = self.sequence

        def send() -> None:
            if self.sequence != mine:
                self.overwritten += 1
            elif self.dds.get_subscription_count() > 0:
                self.dds.publish(msg)

        self.bus.publish(self.topic, msg, send)

    def get_subscription_count(self) -> int:
        return self.dds.get_subscription_count() + self.bus.count(self.topic)

    def __getattr__(self, name: str) -> Any:
        return getattr(self.dds, name)


def route_clock(nodes: Iterable[Any], bus: InProcessBus) -> int:
    """Sim time in-process too: each node's time source takes /clock from the bus instead of its own DDS
    subscription (rclpy's TimeSource keeps the clock's override; its subscription is an internal one, so this
    uses TimeSource's attributes, as rclpy 7 has them). Returns how many were moved."""
    moved = 0
    for node in nodes:
        ts = getattr(node, "_time_source", None)
        sub = getattr(ts, "_clock_sub", None)
        if ts is None or sub is None:
            continue
        node.destroy_subscription(sub)
        ts._clock_sub = None
        bus.subscribe("/clock", ts.clock_callback)
        moved += 1
    return moved


_BUS: InProcessBus | None = None


def activate(nodes: Iterable[str]) -> InProcessBus:
    """This process holds ``nodes`` (contract publisher names): their topics are delivered in-process."""
    from ..contract import published_by

    global _BUS
    _BUS = InProcessBus(t.name for n in nodes for t in published_by(n))
    return _BUS


def deactivate() -> None:
    global _BUS
    _BUS = None


def current() -> InProcessBus | None:
    return _BUS
