"""The procedure as the outer loop's programme: a clock that pauses, steps that end on conditions, counted cycles.

``advance(dt, signals)`` once a sample, after the law and the supervisor (what they did at this sample is what the
procedure judges); the law's next F_r is then ``derivatives(t)``. The programme clock runs only while the procedure
runs: it pauses in a hold or an unload (the procedure's own or the supervisor's) and F_r returns to the programme at
``return_rate`` before it runs again, so a resume is bumpless and no cycle is counted twice.
"""

from __future__ import annotations

import math
from typing import Any

from ...params import SafetyAction
from ..spectra.base import LoadSpectrum
from .compensation import PeakValleyCompensation
from .events import StepRecord
from .measure import MeasuredCycles
from .report import ProcedureReport
from .spec import EndCondition, Procedure, Step
from .state import ProcedureSignals, State
from .waveform import Derivatives, full_cycles, step_duration, step_value

STATUS_PERIOD = 1.0  # s of programme time: the status is published at every change of step or state and this often
PAUSING = (SafetyAction.HOLD, SafetyAction.UNLOAD, SafetyAction.STOP)


class ProcedureRunner(ProcedureReport, LoadSpectrum):
    """A ``LoadSpectrum`` whose F_r comes from a running procedure (core.control.procedure.spec)."""

    @property
    def stateful(self) -> bool:
        return True

    def __init__(self, procedure: Procedure, start: float = 0.0) -> None:
        self.procedure = procedure
        self.start = start
        self.state = State.WAITING
        self.index = 0
        self.tau = 0.0  # programme time in the current step, s
        self._step_start = 0.0  # F_r when the step began
        self._out: Derivatives = (0.0, 0.0, 0.0, 0.0)
        self._fired: set[int] = set()
        self._requests: list[str] = []
        self.cycles_done = 0  # full-amplitude programme cycles of the finished steps
        self._last_full = 0
        self.measured = MeasuredCycles(procedure.sn_curve, procedure.stiffness_reference)
        self.pvc = PeakValleyCompensation(procedure.peak_valley_gain) if procedure.peak_valley_gain else None
        self.records: list[StepRecord] = []
        self.ended: str | None = None
        self.failure_cycle: float | None = None
        self.time = 0.0
        self.status_log: list[tuple[float, dict[str, Any]]] = []  # (time, status) as /rig/procedure_status gives it
        self._status_key: tuple[int, str] | None = None
        self._status_time = -math.inf
        self.resume_from: dict[str, Any] | None = None  # a checkpoint restored (core.control.procedure.checkpoint)
        self.cycle_log: list[tuple[float, ...]] = []  # (t, cycle, step, peak, valley, programmed peak, valley, K)

    # -- the LoadSpectrum interface: the state this sample's advance left -------------------------------------
    @property
    def start_time(self) -> float:
        return self.start

    @property
    def finished(self) -> bool:
        return self.state == State.ENDED

    def value(self, t: float) -> float:
        return 0.0 if t < self.start else self._out[0]

    def derivatives(self, t: float) -> tuple[float, float, float, float]:
        return (0.0, 0.0, 0.0, 0.0) if t < self.start else self._out

    def cycles(self, t: float) -> float:
        return float(self.cycles_done + self._last_full)

    def bounds(self, duration: float) -> tuple[float, float]:
        return self.procedure.bounds()

    def cyclic(self, t: float) -> tuple[float, float, float] | None:
        if self.state != State.RUNNING or self.pvc is not None:  # peak/valley compensation drives the cycles
            return None
        step = self.procedure.steps[self.index]
        if step.kind != "cycles" or step.waveform == "triangle" or step.amplitude == 0.0:
            return None
        phase = step.frequency * self.tau
        if phase < step.taper_in or (step.count and phase >= step.taper_in + step.count):
            return None
        w = 2.0 * math.pi * step.frequency
        return w, w * self.tau - (0.5 * math.pi if step.waveform == "haversine" else 0.0), step.amplitude

    def request(self, what: str) -> str:
        """``end_step`` (fires the step's operator condition), ``hold`` or ``resume``, acted on at the next sample;
        a request the procedure cannot take now raises ValueError with the reason. Returns what will happen."""
        step = self.procedure.steps[self.index]
        allowed = {"end_step": self.state == State.RUNNING and any(c.kind == "operator" for c in
                                                                   step.end + self.procedure.end),
                   "hold": self.state in (State.RUNNING, State.RETURNING),
                   "resume": self.state in (State.HELD, State.UNLOADING)}
        if what not in allowed:
            raise ValueError(f"unknown procedure request {what!r} (end_step, hold, resume)")
        if not allowed[what]:
            why = "has no operator end condition" if what == "end_step" and self.state == State.RUNNING else \
                f"is {self.state}"
            raise ValueError(f"cannot {what.replace('_', ' ')}: step {self.index + 1} ({step.name}) {why}")
        self._requests.append(what)
        return f"{what.replace('_', ' ')} at the next sample (step {self.index + 1}, {step.name})"

    # -- one sample ------------------------------------------------------------------------------------------------
    def advance(self, dt: float, s: ProcedureSignals) -> None:
        """Judge sample ``s`` and move the programme to the next sample; log the status when it is due."""
        self.time = s.time
        if s.time < self.start - 0.5 * dt or self.state == State.ENDED:
            return
        self._advance(dt, s)
        key = (self.index, self.state)
        if key != self._status_key or s.time - self._status_time >= STATUS_PERIOD - 0.5 * dt:
            self._status_key, self._status_time = key, s.time
            self.status_log.append((s.time, self.status()))

    def _advance(self, dt: float, s: ProcedureSignals) -> None:
        if self.state == State.WAITING and self.resume_from is not None:  # a resumed test: back to where it was
            self.measured.start(s.force_noise, 0.0, self.resume_from["measured"]["gate"])
            self._return(s.time, s.force_reference)
        elif self.state == State.WAITING:
            self._begin(0, s.time, 0.0, 0.0)
        if self.measured.detector is None and s.noise_measured:  # the gate once the noise is known (no load before)
            self.measured.start(s.force_noise, max(map(abs, self.bounds(0.0))))
        step = self.procedure.steps[self.index]
        phase = step.frequency * self.tau  # the running full-amplitude cycle's samples count toward its record
        self.measured.sample(s, self.state == State.RUNNING and step.kind == "cycles" and step.taper_in <= phase and
                             (not step.count or phase < step.taper_in + step.count))
        if s.failure is not None:
            self.failure_cycle = self.cycles(s.time)
            self._end(s.time, f"specimen failure ({s.failure}) at cycle {self.failure_cycle:g}")
            return
        requests, self._requests = self._requests, []
        if s.action in PAUSING:
            if self.state != State.INTERLOCK:
                self._pause(s.time, State.INTERLOCK, s.force_reference)
            return
        if self.state == State.INTERLOCK:  # the supervisor was reset: back to the programme from the law's F_r
            self._return(s.time, s.force_reference)
        if "hold" in requests and self.state in (State.RUNNING, State.RETURNING):
            self._pause(s.time, State.HELD, self._out[0], "operator")
        if "resume" in requests and self.state in (State.HELD, State.UNLOADING):
            self.records[-1].events.append((s.time, "operator: resume"))
            self._return(s.time, self._out[0])
        if self.state == State.UNLOADING:
            v0, move = self._out[0], self.procedure.unload_rate * dt
            v = 0.0 if abs(v0) <= move else v0 - math.copysign(move, v0)
            self._out = (v, -math.copysign(self.procedure.unload_rate, v0) if v else 0.0, 0.0, 0.0)
            if v == 0.0:
                self._pause(s.time, State.HELD, 0.0)
            return
        if self.state == State.HELD:
            return
        if self.state == State.RETURNING:
            self._step_returning(dt, s.time)
            return
        self._run(dt, s, "end_step" in requests)

    def _run(self, dt: float, s: ProcedureSignals, operator: bool) -> None:
        self.tau += dt
        step = self.procedure.steps[self.index]
        length = step_duration(step)
        _, full, _ = full_cycles(step, min(self.tau, length))
        if self.tau >= length - 1e-12:  # the natural end: the next step takes the time left over (no bump)
            if full > self._last_full:
                self._cycle_record(s, step, full)
            self._next(s.time, f"{step.kind} complete", self.tau - length)
            return
        self._out = self._value(step, self.tau)
        phase = step.frequency * (self.tau - dt)  # this sample's
        if self.pvc is not None and step.kind == "cycles" and step.taper_in <= phase and \
                (not step.count or phase < step.taper_in + step.count):
            self.pvc.observe(step, step_value(step, self.tau - dt, self._step_start)[0], phase, s.force,
                             full > self._last_full)
        if full > self._last_full:
            self._cycle_record(s, step, full)
        self._last_full = full
        fired = self._fired_condition(s, operator)
        if fired is not None:
            self._act(s.time, fired)

    def _cycle_record(self, s: ProcedureSignals, step: Step, full: int) -> None:
        """A full-amplitude cycle ended: its stiffness and reference (the end condition's), its record."""
        peak, valley, k = self.measured.cycle_done()
        a = abs(step.amplitude)
        self.cycle_log.append((s.time, float(self.cycles_done + full), float(self.index + 1), peak, valley,
                               step.mean + a, step.mean - a, k))

    def _value(self, step: Step, tau: float) -> Derivatives:
        """F_r as the step is driven (peak/valley compensated) ``tau`` into it."""
        return step_value(self.pvc.drive(step) if self.pvc is not None else step, tau, self._step_start)

    def _fired_condition(self, s: ProcedureSignals, operator: bool) -> EndCondition | None:
        step = self.procedure.steps[self.index]
        for i, c in enumerate(step.end + self.procedure.end):
            if i in self._fired:
                continue
            if self._holds(c, s, operator):
                self._fired.add(i)
                return c
        return None

    def _holds(self, c: EndCondition, s: ProcedureSignals, operator: bool) -> bool:
        k = c.kind
        if k == "cycles":
            return self._last_full >= c.value
        if k == "time":
            return self.tau >= c.value
        if k == "force_above":
            return s.force >= c.value
        if k == "force_below":
            return s.force <= c.value
        if k == "position_above":
            return s.position >= c.value
        if k == "position_below":
            return s.position <= c.value
        if k == "stiffness_drop_pct":
            drop, self.measured.last_drop = self.measured.last_drop, None  # judged once per cycle
            return drop is not None and drop >= c.value
        if k == "damage":
            return self.measured.damage >= c.value
        return operator

    def _act(self, t: float, c: EndCondition) -> None:
        step = self.procedure.steps[self.index]
        if c.action == "next":
            self._next(t, c.describe(), None)
        elif c.action == "hold":
            self._pause(t, State.HELD, self._out[0], c.describe())
        elif c.action == "unload":
            self._pause(t, State.UNLOADING, self._out[0], c.describe())
        else:
            self._end(t, f"{c.describe()} in step {self.index + 1} ({step.name})")

    def _begin(self, index: int, t: float, start_level: float, tau: float) -> None:
        self.index, self.tau, self._step_start = index, tau, start_level
        self._fired, self._last_full = set(), 0
        self.measured.step_reversals = 0
        step = self.procedure.steps[index]
        self._out = self._value(step, tau)
        self.state = State.RUNNING
        if self.pvc is not None:
            self.pvc.restart()
        self.records.append(StepRecord(index + 1, step.name, step.kind, t))

    def _finish_record(self, t: float, reason: str) -> None:
        step = self.procedure.steps[self.index]
        ti, full, to = full_cycles(step, self.tau)
        self.records[-1].close(t, reason, ti, full, to, self.measured.step_reversals / 2.0)
        self.cycles_done += full
        self._last_full = 0

    def _next(self, t: float, reason: str, left_over: float | None) -> None:
        """The next step; ``left_over`` is the time past a natural end (None: an end condition cut the step)."""
        step = self.procedure.steps[self.index]
        end_level = (self.pvc.drive(step) if self.pvc else step).end_level(self._step_start) \
            if left_over is not None else self._out[0]
        if left_over is not None:
            self.tau = step_duration(step)
        self._finish_record(t, reason)
        if self.index + 1 >= len(self.procedure.steps):
            self._out = (end_level, 0.0, 0.0, 0.0)
            self._end(t, "completed", closed=True)
            return
        self._begin(self.index + 1, t, end_level, max(0.0, left_over or 0.0))

    def _end(self, t: float, reason: str, closed: bool = False) -> None:
        if not closed and self.records and self.records[-1].end_time is None:
            self._finish_record(t, reason)
        self.ended = reason
        self.state = State.ENDED
        self._out = (self._out[0], 0.0, 0.0, 0.0)

    def _pause(self, t: float, state: str, value: float, why: str = "") -> None:
        self.state = state
        if state != State.UNLOADING:
            self._out = (value, 0.0, 0.0, 0.0)
        if why and self.records:
            self.records[-1].events.append((t, f"{why}: {state}"))

    def _return(self, t: float, from_value: float) -> None:
        self.state = State.RETURNING
        self._out = (from_value, 0.0, 0.0, 0.0)

    def _step_returning(self, dt: float, t: float) -> None:
        target = self._value(self.procedure.steps[self.index], self.tau)[0]
        v = self._out[0]
        gap, move = target - v, self.procedure.return_rate * dt
        if abs(gap) <= move:
            self.state = State.RUNNING
            self._out = self._value(self.procedure.steps[self.index], self.tau)
            return
        self._out = (v + math.copysign(move, gap), math.copysign(self.procedure.return_rate, gap), 0.0, 0.0)
