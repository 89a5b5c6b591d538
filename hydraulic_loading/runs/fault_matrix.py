"""The fault matrix: each injected fault and each limit, what detects it, the action, and measurements.

One definition serves the tests (test/test_faults.py asserts every row) and the docs/safety.md table
(``python -m hydraulic_loading.runs.fault_matrix`` prints it). Offline runner, default (scheduled) law.
"""

from __future__ import annotations

import json
import math
import sys
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from ..scenarios import load_scenario
from .offline import simulate

T0 = 1.0  # faults start here, in steady loading


@dataclass(frozen=True)
class FaultCase:
    name: str
    scenario: str
    overrides: dict[str, Any]
    detector: str | None  # the trip expected first (None: tolerated, nothing but indications)
    action: str  # the action that trip applies
    bound_s: float  # ... within this long of the onset
    final_action: str  # the action in force at the end
    ends_run: bool
    max_excursion_n: float  # the true force may exceed the programme's highest level by at most this
    onset: float = T0
    note: str = ""
    read_cost: tuple[float, int, float] | None = None  # realtime on a virtual clock: each of n reads from onset costs s


P = 2e-4
SENSOR = {"fault.start": T0}
CASES: list[FaultCase] = [
    FaultCase("sensor dropout (all sensors, 0.1 s)", "constant_force",
              {**SENSOR, "fault.kind": "dropout", "fault.signal": "all", "fault.duration": 0.1},
              "stale sensor sample", "stop", 20 * P + 3 * P, "stop", True, 5.0, note="watchdog: 20 periods"),
    FaultCase("NaN on the load cell", "constant_force",
              {**SENSOR, "fault.kind": "nan_value", "fault.signal": "force", "fault.duration": 0.05},
              "invalid force", "stop", 3 * P, "stop", True, 5.0, note="validity check"),
    FaultCase("load cell stuck, sine loading", "sine", {**SENSOR, "fault.kind": "stuck", "fault.signal": "force"},
              "stuck force", "stop", 30 * P, "stop", True, 5.0, note="frozen reading while the piston moves"),
    FaultCase("position sensor stuck, sine loading", "sine",
              {**SENSOR, "fault.kind": "stuck", "fault.signal": "position"},
              "stuck position", "stop", 30 * P, "stop", True, 5.0, note="frozen reading while the load moves"),
    FaultCase("pressure B stuck, sine loading", "sine", {**SENSOR, "fault.kind": "stuck", "fault.signal": "pressure_b"},
              "stuck pressure_b", "stop", 30 * P, "stop", True, 5.0, note="frozen reading while the piston moves"),
    FaultCase("spike +500 N on the load cell (one sample)", "constant_force",
              {**SENSOR, "fault.kind": "spike", "fault.signal": "force", "fault.magnitude": 500.0},
              "implausible force", "indicate", 3 * P, "indicate", False, 5.0, note="sample rejected"),
    FaultCase("noise burst 5 N std on the load cell, 0.2 s", "constant_force",
              {**SENSOR, "fault.kind": "noise_burst", "fault.signal": "force", "fault.duration": 0.2,
               "fault.magnitude": 5.0}, None, "none", 0.0, "none", False, 5.0, note="tolerated"),
    FaultCase("latency 2 ms (10 samples) on all sensors", "constant_force",
              {**SENSOR, "fault.kind": "latency", "fault.signal": "all", "fault.magnitude": 0.002},
              "pressure B low", "indicate", 0.5, "stop", True, 50.0, note="the loop limit-cycles"),
    FaultCase("supply pressure loss to 20 %, sine loading", "sine",
              {**SENSOR, "fault.kind": "supply_loss", "fault.magnitude": 0.2},
              "force error", "hold", 0.1, "hold", False, 5.0, note="tracking-error limit"),
    FaultCase("specimen fracture", "constant_force", {**SENSOR, "fault.kind": "fracture"},
              "fracture", "hold", 3 * P, "hold", False, 5.0, note="health: load lost; position hold where the piston is"),
    FaultCase("gradual stiffness degradation 2e4 N/(m s), sine", "sine",
              {**SENSOR, "fault.kind": "degradation", "fault.magnitude": 2e4},
              "stiffness drop", "hold", 3.0, "hold", False, 5.0, note="health: K_m_hat 10 % below its value"),
    FaultCase("limit: contact force above 210 N (a 200 N hold, the specimen stiffens x1.5)", "stiffness_change",
              {"safety.contact_force_high": 210.0}, "contact force high", "unload", 0.02, "unload", False, 20.0,
              onset=5.0, note="the jump's +8.3 % is the physics of case 4.2; unload at 5000 N/s"),
    FaultCase("limit: stroke end at 0.12 m", "constant_force", {"safety.position_high": 0.12},
              "position high", "stop", 0.2, "stop", True, 5.0, onset=0.0, note="target position is 0.143 m"),
    FaultCase("limit: velocity magnitude above 0.5 m/s", "constant_force", {"safety.velocity_limit": 0.5},
              "velocity high", "hold", 0.1, "hold", False, 5.0, onset=0.0, note="the approach is at 1 m/s"),
    FaultCase("limit: chamber pressure above 6 MPa", "constant_force", {"safety.pressure_high": 6.0e6},
              "pressure A high", "indicate", 0.3, "indicate", False, 5.0, onset=0.0, note="P_A reaches 6.06 MPa"),
    FaultCase("in range but unstable: the controller's supply pressure 100x too low", "constant_force",
              {"nominal.supply_pressure": 1e5}, "valve chatter", "stop", 0.2, "stop", True, 5.0, onset=0.0,
              note="chatter detector: the command's step-to-step change above 3 V RMS; the observer and the position "
                   "law share the wrong P_s (one nominal model), so the chatter builds over 0.18 s"),
    FaultCase("control loop stalled 50 ms (realtime: SIGSTOP, a higher-priority hog)", "constant_force", {},
              "overrun", "unload", 0.05 + 2 * P, "unload", False, 5.0, read_cost=(0.05, 1, T0),
              note="overrun policy: a read 10 ms or more after the last"),
    FaultCase("control loop 1.2 periods late for 10 ticks (realtime)", "constant_force", {},
              "overrun", "unload", 0.01, "unload", False, 5.0, read_cost=(1.2 * P, 10, T0),
              note="overrun policy: 5 consecutive deadline misses"),
    FaultCase("limit: valve saturated > 20 ms (the paper's fixed law, old start e(0) = 0)", "constant_force",
              {"outer.damping_mode": "fixed", "outer.initial_state": "reference", "safety.approach_protection": False,
               "safety.saturation_time_limit": 0.02}, "valve saturation", "hold",
              0.03, "hold", False, 1e9, onset=0.0, note="the command steps to x_r: it rams at full valve opening"),
]


@dataclass
class Measured:
    case: str
    detector: str | None
    action: str | None
    final_action: str
    time_to_action_s: float | None
    run_ended: bool
    ended_at_s: float
    excursion_n: float
    trips: list[dict[str, Any]] = field(default_factory=list)


def run_case(case: FaultCase, duration: float = 4.0) -> Measured:
    config, _ = load_scenario(case.scenario, {"duration": max(duration, case.onset + 1.5), **case.overrides})
    if case.read_cost is not None:  # the realtime loop on a virtual clock: the stall acts on the plant as on a rig
        from ..realtime.virtual import late_loop_kwargs
        from .realtime import run_realtime

        cost, n, at = case.read_cost
        first = int(round(at / config.run.control_period))
        res = run_realtime(config, **late_loop_kwargs(lambda k: cost if first <= k < first + n else 0.0))
    else:
        res = simulate(config)
    s = res.series
    trips = res.extra["trips"]
    first = next((tr for tr in trips if tr["action"] != "indicate" or case.detector is not None), None)
    if case.detector is not None:
        first = next((tr for tr in trips if tr["source"] == case.detector), None)
    true_force = np.maximum(s["stiffness_true"] * (s["position"] - s["contact_position_true"]), 0.0)
    after = s["time"] >= case.onset
    excursion = float(np.max(true_force[after]) - np.max(s["force_reference"])) if np.any(after) else 0.0
    n = config.run.steps
    # realtime: samples the late loop never read are gaps in its series, not an early end
    ended = res.extra["realtime"]["stop_reason"] is not None if "realtime" in res.extra else len(s["time"]) < n
    return Measured(
        case.name, first["source"] if first else None, first["action"] if first else None, res.extra["safety_action"],
        (first["time"] - case.onset) if first else None, ended, float(s["time"][-1]), excursion, trips,
    )


def matrix_markdown(rows: list[tuple[FaultCase, Measured]]) -> str:
    lines = ["| fault / limit | detected by | action | time to action | then | run | peak force excursion |",
             "|---|---|---|---|---|---|---|"]
    for case, m in rows:
        t = "-" if m.time_to_action_s is None else f"{m.time_to_action_s * 1e3:.1f} ms"
        run = f"ends at {m.ended_at_s:.4f} s" if m.run_ended else "continues"
        det = m.detector or "nothing trips"
        later = ", ".join(f"{tr['source']} -> {tr['action']}" for tr in m.trips if tr["source"] != m.detector)[:120]
        lines.append(f"| {case.name} ({case.note}) | {det} | {m.action or 'none'} | {t} | {later or '-'} | {run} | "
                     f"{m.excursion_n:+.1f} N |")
    return "\n".join(lines)


def main() -> int:
    rows = [(c, run_case(c)) for c in CASES]
    if "--json" in sys.argv:
        print(json.dumps([asdict(m) for _, m in rows], default=lambda o: None if isinstance(o, float) and math.isnan(o) else str(o)))
    else:
        print(matrix_markdown(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
