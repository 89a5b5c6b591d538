"""One control step in the canonical order: the stages of core.stages called in sequence (the offline runner).

Sample k at t_k (period T_s):
  1. bench -> sensor sample y_k = (x_p, F_1, P_A, P_B)               BenchStage     (bench_simulator)
  2. outer(y_k, feedback_k-1) -> raw position command, F_r, ...       OuterStage     (impedance_controller)
  3. observer(x_p,k, U_{k-1}) -> x_hat_k                              ObserverStage  (rbf_observer)
     U_{k-1} = u_{k-1} sqrt(P_s - sign(u_{k-1}) P_L,k-1)
  4. inner(x_p,k, x_hat_k, raw command_k, P_L,k) -> u_k               InnerStage     (position_controller)
  5. bench integrates [t_k, t_k+1] with u_k held                       BenchStage     (bench_simulator)

Each node of the graph runs one of these stages on the same inputs, so the graph equals this loop by
construction (tested to 1e-6 N in every mode).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .bench.plant import BenchPlant, GroundTruth, SensorSample
from .config import RigConfig
from .control.force.controller import ImpedanceController, OuterOutput
from .control.position.law import ValveCommand
from .control.position.observer import StateEstimate
from .control.procedure import build_programme
from .control.safety import SafetySupervisor
from .control.spectra import LoadSpectrum
from .stages import BenchStage, Feedback, InnerStage, ObserverStage, OuterStage

__all__ = ["ControlCore", "ObserverStage", "RigLoop", "StepRecord"]


@dataclass(slots=True)
class StepRecord:
    """Everything one step produced (for recording and analysis)."""

    sample: SensorSample
    truth: GroundTruth
    outer: OuterOutput
    estimate: StateEstimate
    valve: ValveCommand


@dataclass(slots=True)
class ControlStep:
    """What the controller computed from one sample."""

    outer: OuterOutput
    estimate: StateEstimate
    valve: ValveCommand


class ControlCore:
    """Steps 2-4 of one control period (outer, observer, inner): what the controller computes from sample k.

    ``step(t, sample)`` -> (OuterOutput, StateEstimate, ValveCommand); a missing sample is ``None``. The offline
    loop, the realtime controller and every hardware interface call this one function, so all give the same
    numbers. ``stopped`` is True once the supervisor's action is ``stop`` (the valve command is then null).
    """

    def __init__(self, config: RigConfig, spectrum: LoadSpectrum | None = None) -> None:
        self.dt = config.run.control_period
        self.outer_stage = OuterStage(config.outer, config.estimator, spectrum or build_programme(config.spectrum),
                                      config.safety)
        self.observer = ObserverStage(config.observer, config.nominal)
        self.inner_stage = InnerStage(config.inner, self.dt, config.nominal)
        self.feedback = Feedback()
        self.stopped = False
        self.finished = False  # the programme has ended (a procedure's end): the run ends, the valve not nulled
        # discretise now for the period, not at the first step (a realtime loop's first tick would pay for it)
        self.observer.observer.design(self.dt)
        command_filter = getattr(self.inner_stage.law, "filter", None)
        if command_filter is not None:
            command_filter.design(self.dt)

    def skip(self, periods: int) -> None:
        """``periods`` samples were taken by the hardware but never given to the controller (a late loop)."""
        if not self.observer._first:
            self.observer.skip(self.dt, periods)

    def step(self, t: float, y: SensorSample | None) -> ControlStep:
        dt = self.dt
        outer = self.outer_stage.step(dt, t, y, self.feedback)
        out, x, run = outer.output, outer.sample.position, outer.run
        est = self.observer.step(dt, x)
        p_l = outer.sample.load_pressure
        valve = self.inner_stage.step(dt, x, est, out.position_command, out.feedforward, run, p_l)
        self.stopped = not run
        self.finished = self.outer_stage.law.spectrum.finished
        self.observer.applied(valve.voltage, p_l)
        fb = self.feedback  # what the supervisor of the next sample knows (updated in place: no allocation)
        fb.velocity, fb.valve_saturated, fb.voltage = est.velocity, valve.saturated, valve.voltage
        return ControlStep(out, est, valve)


class RigLoop:
    """The four stages wired in the canonical order; ``step()`` runs one control period.

    Around the canonical order sit the protections (core.control.safety, in the outer stage): injected sensor
    faults (core.bench.faults) are applied to the samples; a missing or invalid sample is not given to the
    controllers (they keep the last valid one) and counts toward the watchdog; the supervisor's latched
    action goes to the outer loop (hold / unload) and, for ``stop``, the valve goes to null and the run ends.
    """

    def __init__(self, config: RigConfig, spectrum: LoadSpectrum | None = None) -> None:
        self.config = config
        self.dt = config.run.control_period
        self.bench = BenchStage(config.plant, config.sensors, config.valve, config.fault, self.dt)
        self.control = ControlCore(config, spectrum)
        self.outer_stage, self.observer, self.inner_stage = self.control.outer_stage, self.control.observer, \
            self.control.inner_stage
        self.stopped = False
        self.finished = False

    # the stages' parts, by the names the runners and tests use
    @property
    def plant(self) -> BenchPlant:
        return self.bench.plant

    @property
    def outer(self) -> ImpedanceController:
        return self.outer_stage.law

    @property
    def inner(self) -> Any:
        return self.inner_stage.law

    @property
    def safety(self) -> SafetySupervisor:
        return self.outer_stage.supervisor

    @property
    def k(self) -> int:
        return self.bench.k

    def step(self) -> StepRecord:
        reading = self.bench.sample()
        c = self.control.step(self.bench.k * self.dt, reading.sample)
        self.stopped = self.control.stopped
        self.finished = self.control.finished
        self.bench.advance(c.valve.voltage)
        return StepRecord(reading.raw, reading.truth, c.outer, c.estimate, c.valve)
