"""One control step in the canonical order, shared by the offline runner and mirrored by the node graph.

Sample k at t_k (period T_s):
  1. plant -> sensor sample y_k = (x_p, F_1, P_A, P_B)              (bench_simulator)
  2. outer loop(y_k) -> raw position command, F_r, K_m_hat, x_e_hat  (impedance_controller)
  3. observer(x_p,k, U_{k-1}) -> x_hat_k                             (rbf_observer)
     U_{k-1} = u_{k-1} sqrt(P_s - sign(u_{k-1}) P_L,k-1)
  4. inner loop(x_p,k, x_hat_k, raw command_k, P_L,k) -> u_k         (position_controller)
  5. plant integrates [t_k, t_k+1] with u_k held                      (bench_simulator)
"""

from __future__ import annotations

from dataclasses import dataclass

from .faults import PlantFaultSchedule, SensorFaults
from .inner import ValveCommand, build_position_controller
from .observer import RBFObserver, StateEstimate, load_flow_input
from .outer import ImpedanceController, OuterOutput
from .params import ObserverParams, RigConfig
from .plant import BenchPlant, GroundTruth, SensorSample
from .safety import SafetySignals, SafetySupervisor
from .spectra import LoadSpectrum, build_spectrum


@dataclass(slots=True)
class StepRecord:
    """Everything one step produced (for recording and analysis)."""

    sample: SensorSample
    truth: GroundTruth
    outer: OuterOutput
    estimate: StateEstimate
    valve: ValveCommand


class ObserverStage:
    """The observer plus the bookkeeping of the last applied valve input (what rbf_observer does).

    The estimate starts at the first position sample, at rest.
    """

    def __init__(self, params: ObserverParams) -> None:
        self.observer = RBFObserver(params)
        self.last_voltage = 0.0
        self.last_load_pressure = 0.0
        self._first = True

    def step(self, dt: float, position: float) -> StateEstimate:
        """Estimate at this sample from x_p and the input applied over the last period."""
        if self._first:
            self.observer.x1 = position
            self._first = False
        p = self.observer.params
        flow = load_flow_input(self.last_voltage, self.last_load_pressure, p.supply_pressure)
        return self.observer.step(dt, position, flow)

    def applied(self, voltage: float, load_pressure: float) -> None:
        """Remember the valve voltage applied from this sample on, and P_L measured at it."""
        self.last_voltage = voltage
        self.last_load_pressure = load_pressure


class RigLoop:
    """Plant and controllers wired in the canonical order; ``step()`` runs one control period.

    Around the canonical order sit the protections (core.safety): injected sensor faults (core.faults)
    are applied to the samples; a missing or invalid sample is not given to the controllers (they
    keep the last valid one) and counts toward the watchdog; the supervisor's latched action goes
    to the outer loop (hold / unload) and, for ``stop``, the valve goes to null and the run ends.
    """

    def __init__(self, config: RigConfig, spectrum: LoadSpectrum | None = None) -> None:
        self.config = config
        self.dt = config.run.control_period
        self.plant_faults = PlantFaultSchedule(config.plant, config.fault)
        self.plant = BenchPlant(self.plant_faults.initial(), config.sensors, config.valve)
        self.outer = ImpedanceController(config.outer, config.estimator, spectrum or build_spectrum(config.spectrum))
        self.outer.set_protection(config.safety)
        self.observer = ObserverStage(config.observer)
        self.inner = build_position_controller(config.inner, self.dt)
        self.faults = SensorFaults(config.fault)
        self.safety = SafetySupervisor(config.safety, cycle_counter=self.outer.spectrum.cycles)
        self._faulty = config.fault.kind != "none"
        self.k = 0
        self.stopped = False
        self._last_valid: SensorSample | None = None
        self._stale = 0
        self._last_valve: ValveCommand | None = None

    def step(self) -> StepRecord:
        dt = self.dt
        t = self.k * dt
        self.plant_faults.update(self.plant, t)
        raw = self.plant.measure()
        truth = self.plant.truth()
        y = self.faults.apply(t, raw) if self._faulty else raw
        sup = self.safety
        if y is not None and sup.sample_ok(t, y.position, y.force, y.pressure_a, y.pressure_b, dt):
            self._last_valid, self._stale = y, 0
        else:
            self._stale += 1
            sup.stale(t, "sensor sample", self._stale, sup.cycles_at(t))
        y = self._last_valid if self._last_valid is not None else raw
        out = self.outer.step(dt, t, y.position, y.force)
        est = self.observer.step(dt, y.position)
        p_l = y.pressure_a - y.pressure_b
        if sup.action == "stop":
            valve = ValveCommand(0.0, 0.0, False, y.position, 0.0)  # valve null, controllers frozen
            self.stopped = True
        else:
            valve = self.inner.step(dt, y.position, est, out.position_command, p_l, out.feedforward)
        self.observer.applied(valve.voltage, p_l)
        sig = SafetySignals(t, out.force, out.force_reference, y.position, est.velocity, y.pressure_a, y.pressure_b,
                            valve.saturated, out.stiffness, out.in_contact,
                            force_noise=out.force_noise)
        action = sup.step(dt, sig)
        self.outer.set_action(action, t, self.config.safety.unload_rate)
        self.plant.step(dt, valve.voltage)
        self.k += 1
        self.plant.time = self.k * dt  # sample times exactly k * T_s, as the node graph stamps them
        return StepRecord(raw if raw is not None else y, truth, out, est, valve)
