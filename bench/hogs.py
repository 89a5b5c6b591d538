"""CPU hogs beside a benchmark's runs (the realtime benches measure under load)."""

from __future__ import annotations

import multiprocessing as mp
from collections.abc import Iterator
from contextlib import contextmanager


def _hog() -> None:
    while True:
        pass


@contextmanager
def cpu_hogs(n: int) -> Iterator[None]:
    """``n`` busy processes for the duration of the block."""
    hogs = [mp.Process(target=_hog, daemon=True) for _ in range(n)]
    for h in hogs:
        h.start()
    try:
        yield
    finally:
        for h in hogs:
            h.terminate()
