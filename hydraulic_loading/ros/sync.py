"""The nodes' per-sample synchroniser (no rclpy): inputs stamped with their sample k are collected until sample k
has all of them; complete samples are handed over in order, and partial ones older than the next sample are
dropped (a sample the bench resent, or one whose input was lost, is never stepped twice or out of order)."""

from __future__ import annotations

from typing import Any


class SampleSync:
    """``put(k, name, value)`` -> the samples now complete, oldest first, as (k, {name: value}).

    A ``held`` input stays in force until the next one (the valve command applied over the period): when sample k
    comes and an earlier sample that never came holds the newest such value (the samples between were lost to a
    sensor dropout), that value is carried to k, as the valve held it."""

    def __init__(self, inputs: tuple[str, ...], held: tuple[str, ...] = ()) -> None:
        self.inputs = inputs
        self.held = held
        self.next_k = 0  # the oldest sample still to be handed over
        self._slots: dict[int, dict[str, Any]] = {}

    def put(self, k: int, name: str, value: Any) -> list[tuple[int, dict[str, Any]]]:
        if k < self.next_k:
            return []
        slot = self._slots.setdefault(k, {})
        slot[name] = value
        if name not in self.held:
            for h in self.held:
                if h not in slot:
                    earlier = [j for j, s in self._slots.items() if j < k and h in s and name not in s]
                    if earlier:
                        slot[h] = self._slots[max(earlier)][h]
        if len(slot) < len(self.inputs):
            return []
        ready = sorted(j for j, s in self._slots.items() if len(s) == len(self.inputs))
        out = [(j, self._slots.pop(j)) for j in ready]
        self.next_k = out[-1][0] + 1
        self.drop_before(self.next_k)
        return out

    def drop_before(self, k: int) -> None:
        """Forget every partial sample before ``k`` (and hand over nothing before it)."""
        self.next_k = max(self.next_k, k)
        for j in [j for j in self._slots if j < self.next_k]:
            del self._slots[j]
