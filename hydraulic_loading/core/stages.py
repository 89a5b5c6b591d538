"""The per-step stages of the rig, each one loop element with one ``step``, composed by both runtimes (issue 13).

``RigLoop`` (core.loop) calls them in the documented order in one process; each node of the graph runs one
of them and only translates messages and parameters:

    BenchStage     faults + plant + sensors + sample clock; a non-finite command means valve null   bench_simulator
    OuterStage     sample validity + impedance law + estimator + safety supervisor + its action      impedance_controller
    ObserverStage  the RBF observer with the valve input applied over the last period                rbf_observer
    InnerStage     command filter + position law; stop or invalid input means valve null             position_controller

The supervisor of the outer stage sees the velocity estimate and the valve saturation of the previous sample
(what the graph can know when the sample arrives: the observer and the inner loop answer it later).
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass

from .bench.faults import PlantFaultSchedule, SensorFaults
from .bench.plant import BenchPlant, GroundTruth, SensorSample
from .control.force.controller import ImpedanceController, OuterOutput
from .control.position.factory import build_position_controller
from .control.position.law import ControllerInputError, ValveCommand
from .control.position.observer import RBFObserver, StateEstimate, load_flow_input
from .control.procedure import ProcedureRunner, ProcedureSignals, build_programme
from .control.safety import SafetySignals, SafetySupervisor
from .control.spectra import LoadSpectrum
from .params import (
    EstimatorParams,
    FaultParams,
    InnerParams,
    NominalParams,
    ObserverParams,
    OuterParams,
    PlantParams,
    SafetyAction,
    SafetyParams,
    SensorParams,
    SpectrumParams,
    ValveParams,
)

SPECIMEN_FAILURES = ("fracture", "stiffness drop")  # supervisor trips that end a procedure as a specimen failure


@dataclass(slots=True)
class BenchReading:
    """Sample k as the bench gives it."""

    sample: SensorSample | None  # what the sensors send (None: a dropout)
    raw: SensorSample  # what they measured before any injected fault
    truth: GroundTruth


@dataclass(slots=True)
class OuterStep:
    """What the outer stage gives for one sample."""

    output: OuterOutput
    sample: SensorSample  # the sample the law used: this one, or the last valid one
    run: bool  # the inner loop may run on it (False once the supervisor stopped)


class BenchStage:
    """The bench for one control period: ``sample()`` gives sample k (faults applied, ``None`` for a dropout)
    and the truth at t_k = k T_s, the same reading however often it is asked for (a resent sample is the sample
    the sensors took: its noise is drawn once); ``advance(u)`` integrates [t_k, t_k+1] with u held (a non-finite
    u is valve null) and moves to k + 1."""

    def __init__(self, plant: PlantParams, sensors: SensorParams, valve: ValveParams, fault: FaultParams,
                 period: float) -> None:
        self.period = period
        self.plant_faults = PlantFaultSchedule(plant, fault)
        self.plant = BenchPlant(self.plant_faults.initial(), sensors, valve)
        self.faults = SensorFaults(fault)
        self._faulty = fault.kind != "none"
        self.k = 0
        self.invalid_commands = 0
        self._reading: tuple[int, BenchReading] | None = None

    def sample(self) -> BenchReading:
        """Sample k: what the sensors send, what they measured before any injected fault, the truth."""
        if self._reading is not None and self._reading[0] == self.k:
            return self._reading[1]
        t = self.k * self.period
        self.plant_faults.update(self.plant, t)
        raw = self.plant.measure()
        truth = self.plant.truth()
        reading = BenchReading(self.faults.apply(t, raw) if self._faulty else raw, raw, truth)
        self._reading = (self.k, reading)
        return reading

    def peek_values(self) -> tuple[float, ...]:
        """(x_p, F_1, P_A, P_B) of the sample now as the sensors would send it, faults applied, without drawing the
        sensors' noise (a check before sample 0; a dropout gives (nan,))."""
        y: SensorSample | None = self.plant.peek()
        if self._faulty and y is not None:
            y = copy.deepcopy(self.faults).apply(self.k * self.period, y)
        return (y.position, y.force, y.pressure_a, y.pressure_b) if y is not None else (math.nan,)

    def advance(self, voltage: float) -> float:
        """Integrate one period with ``voltage`` held; returns the voltage applied."""
        voltage = self._finite(voltage)
        self.plant.step(self.period, voltage)
        self.k += 1
        self.plant.time = self.k * self.period  # sample times exactly k T_s
        return voltage

    def advance_piecewise(self, changes: list[tuple[float, float]]) -> None:
        """Integrate one period with the voltage changing within it: ``changes`` are (offset from t_k in s,
        voltage from then on), the first at offset 0 (a command written late acts late, as on a rig)."""
        if len(changes) == 1:
            self.advance(changes[0][1])
            return
        for i, (start, voltage) in enumerate(changes):
            end = changes[i + 1][0] if i + 1 < len(changes) else self.period
            if end > start:
                self.plant.step(end - start, self._finite(voltage))
        self.k += 1
        self.plant.time = self.k * self.period

    def _finite(self, voltage: float) -> float:
        if math.isfinite(voltage):
            return voltage
        self.invalid_commands += 1
        return 0.0

    def set_params(self, part: str, obj: object) -> None:
        if part == "plant":
            self.plant.set_params(obj)  # type: ignore[arg-type]
        elif part == "sensors":
            self.plant.sensors.set_params(obj)  # type: ignore[arg-type]
        elif part == "valve":
            self.plant.set_valve(obj)  # type: ignore[arg-type]


class ObserverStage:
    """The observer plus the bookkeeping of the last applied valve input (what rbf_observer does).

    The estimate starts at the first position sample, at rest.
    """

    def __init__(self, params: ObserverParams, nominal: NominalParams | None = None) -> None:
        self.observer = RBFObserver(params, nominal)
        self.last_voltage = 0.0
        self.last_load_pressure = 0.0
        self.last_position = 0.0
        self.invalid_inputs = 0
        self._first = True

    def step(self, dt: float, position: float) -> StateEstimate:
        """Estimate at this sample from x_p and the input applied over the last period; an invalid x_p (not finite,
        outside the sensor's physical range) is not given to the observer: the last valid one is, and it is counted."""
        if not -1.0 <= position <= 1.0:  # NaN fails too
            self.invalid_inputs += 1
            position = self.last_position
        self.last_position = position
        if self._first:
            self.observer.x1 = position
            self._first = False
        flow = load_flow_input(self.last_voltage, self.last_load_pressure, self.observer.nominal.supply_pressure)
        return self.observer.step(dt, position, flow)

    def skip(self, dt: float, periods: int) -> None:
        """``periods`` samples the controller never got (a late loop): the estimate runs on the model with the
        input that was held meanwhile, so the next sample does not look like a jump over one period."""
        flow = load_flow_input(self.last_voltage, self.last_load_pressure, self.observer.nominal.supply_pressure)
        for _ in range(periods):
            self.observer.predict(dt, flow)

    def applied(self, voltage: float, load_pressure: float) -> None:
        """Remember the valve voltage applied from this sample on, and P_L measured at it."""
        self.last_voltage = voltage
        self.last_load_pressure = load_pressure


@dataclass(slots=True)
class Feedback:
    """What the outer stage's supervisor knows of the other stages: the previous sample's answers."""

    velocity: float = 0.0  # x2_hat, m/s
    valve_saturated: bool = False
    voltage: float = 0.0  # u, V


class OuterStage:
    """``step(dt, t, sample, feedback)`` -> OuterOutput: an invalid or missing sample is not given to the law
    (the last valid one is, and the watchdog counts it); the supervisor's latched action goes to the law."""

    def __init__(self, outer: OuterParams, estimator: EstimatorParams, spectrum: SpectrumParams | LoadSpectrum,
                 safety: SafetyParams) -> None:
        spec = spectrum if isinstance(spectrum, LoadSpectrum) else build_programme(spectrum)
        self.law = ImpedanceController(outer, estimator, spec)
        self.law.set_protection(safety)
        saved = spec.resume_from.get("tare") if isinstance(spec, ProcedureRunner) and spec.resume_from else None
        if saved:  # a resumed test keeps its load cell's zero: the specimen may be loaded now
            tare = self.law.tare
            tare.offset, tare.sigma, tare.n, tare.frozen = float(saved[0]), float(saved[1]), int(saved[2]), True
        self.supervisor = SafetySupervisor(safety, cycle_counter=spec.cycles)
        self.safety = safety
        self.last_valid: SensorSample | None = None
        self.stale = 0

    @property
    def stopped(self) -> bool:
        return self.supervisor.action == SafetyAction.STOP

    def step(self, dt: float, t: float, sample: SensorSample | None, feedback: Feedback) -> OuterStep:
        """One sample or None (a dropout); the supervision of this sample acts from the next one, as on the graph,
        and sample validity is part of it."""
        sup = self.supervisor
        if sample is not None and sup.sample_ok(t, sample.position, sample.force, sample.pressure_a,
                                                sample.pressure_b, dt):
            self.last_valid, self.stale = sample, 0
        else:
            self.stale += 1
            sup.stale(t, "sensor sample", self.stale, sup.cycles_at(t))
        used = self.last_valid if self.last_valid is not None else (sample or SensorSample(t, 0.0, 0.0, 0.0, 0.0))
        x = used.position
        out = self.law.step(dt, t, x, used.force)
        run = sup.action != SafetyAction.STOP
        sig = SafetySignals(t, out.force, out.force_reference, x, feedback.velocity, used.pressure_a, used.pressure_b,
                            feedback.valve_saturated, out.stiffness, out.in_contact, force_noise=out.force_noise,
                            valve_voltage=feedback.voltage)
        trips = len(sup.trips)
        action = sup.step(dt, sig)
        self.law.set_action(action, t, self.safety.unload_rate)
        failure = next((tr.source for tr in sup.trips[trips:] if tr.source in SPECIMEN_FAILURES), None)
        if failure is not None:
            self.law.hold_at(x)  # a specimen failure under hold: position hold where the piston is
        programme = self.law.spectrum
        if isinstance(programme, ProcedureRunner):  # the procedure judges this sample, then moves on
            programme.advance(dt, ProcedureSignals(t, out.force, x, out.stiffness, out.in_contact, out.force_noise,
                                                   action, out.force_reference, failure, self.law.tare.frozen))
        return OuterStep(out, used, run)

    def set_params(self, part: str, obj: object) -> None:
        if part == "outer":
            self.law.set_params(obj)  # type: ignore[arg-type]
        elif part == "estimator":
            self.law.set_estimator_params(obj)  # type: ignore[arg-type]
        elif part == "spectrum":
            self.law.spectrum = build_programme(obj)  # type: ignore[arg-type]
            self.supervisor.cycle_counter = self.law.spectrum.cycles
        elif part == "safety":
            self.safety = obj  # type: ignore[assignment]
            self.supervisor.params = obj  # type: ignore[assignment]
            self.law.set_protection(obj)  # type: ignore[arg-type]


class InnerStage:
    """``step(dt, position, estimate, command, run, load_pressure)`` -> ValveCommand; ``run`` False (the
    supervisor stopped) or an invalid input gives valve null (counted), never a NaN."""

    def __init__(self, params: InnerParams, period: float, nominal: NominalParams | None = None) -> None:
        self.law = build_position_controller(params, period, nominal)
        self.invalid_inputs = 0
        self.last_error: str | None = None

    def step(self, dt: float, position: float, estimate: StateEstimate, command: float,
             feedforward: tuple[float, float, float], run: bool, load_pressure: float) -> ValveCommand:
        if not run:
            return ValveCommand(0.0, 0.0, False, position, 0.0)  # stop: valve null, the law frozen
        try:
            return self.law.step(dt, position, estimate, command, load_pressure, feedforward)
        except ControllerInputError as exc:
            self.invalid_inputs += 1
            self.last_error = str(exc)
            return ValveCommand(0.0, 0.0, False, position, 0.0)

    def set_params(self, params: InnerParams) -> None:
        self.law.set_params(params)

    def set_nominal(self, nominal: NominalParams) -> None:
        self.law.set_nominal(nominal)
