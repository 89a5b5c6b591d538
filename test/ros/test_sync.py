"""The nodes' per-sample synchroniser (ros.sync), without ROS."""

from hydraulic_loading.ros.sync import SampleSync


def test_a_sample_is_handed_over_once_all_its_inputs_came_in_any_order():
    sync = SampleSync(("x", "f"))
    assert sync.put(0, "f", 1.0) == []
    assert sync.put(0, "x", 2.0) == [(0, {"f": 1.0, "x": 2.0})]
    assert sync.next_k == 1 and sync.put(0, "x", 3.0) == []  # a resent sample is not stepped twice


def test_complete_samples_come_in_order_and_older_partial_ones_are_dropped():
    sync = SampleSync(("x", "f"))
    sync.put(1, "x", 1.0)  # sample 1 lost its force
    sync.put(3, "x", 3.0)
    sync.put(2, "x", 2.0)
    assert sync.put(3, "f", 30.0) == [(3, {"x": 3.0, "f": 30.0})]
    assert sync.put(2, "f", 20.0) == []  # older than the newest stepped: dropped, never out of order
    assert sync.next_k == 4 and not sync._slots


def test_drop_before_skips_a_sample_answered_otherwise():
    sync = SampleSync(("x", "f"))
    sync.put(5, "x", 1.0)
    sync.drop_before(6)
    assert sync.put(5, "f", 1.0) == [] and sync.next_k == 6


def test_a_held_input_is_carried_over_samples_that_never_came():
    """A sensor dropout: samples 3-5 never come; the command answering 2 (put for sample 3) is still in force when
    sample 6 comes, and sample 6 is complete with it."""
    sync = SampleSync(("pos", "valve"), held=("valve",))
    assert sync.put(2, "valve", 0.1) == [] and [k for k, _ in sync.put(2, "pos", 1.0)] == [2]
    assert sync.put(3, "valve", 0.2) == []
    assert sync.put(6, "pos", 1.5) == [(6, {"pos": 1.5, "valve": 0.2})]
    assert sync.next_k == 7 and sync.put(3, "pos", 9.9) == []  # the old partial sample is gone
    plain = SampleSync(("pos", "valve"))  # without: sample 6 waits for a command that never comes
    plain.put(3, "valve", 0.2)
    assert plain.put(6, "pos", 1.5) == []
