"""Run metrics from a configuration (core.analysis.run_metrics): the load events a run has and its headline row."""

from hydraulic_loading.core.analysis.run_metrics import run_events
from hydraulic_loading.core.config import RigConfig
from hydraulic_loading.core.control.spectra import build_spectrum


def test_events_are_the_approach_the_steps_and_the_stiffness_changes_within_the_run():
    cfg = RigConfig().with_values({"duration": 6.0, "spectrum.kind": "steps", "spectrum.step_times": [0.0, 2.5, 5.0, 7.5],
                                   "spectrum.step_values": [500.0, 1000.0, 1500.0, 1000.0],
                                   "plant.stiffness_step_time": 4.0})
    events = run_events(cfg, build_spectrum(cfg.spectrum))
    times = sorted(e.time for e in events)
    assert times == [0.0, 2.5, 4.0, 5.0]  # 7.5 s is beyond the 6 s run
