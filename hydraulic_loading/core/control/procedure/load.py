"""Reading a procedure file (YAML): every error is one line naming the file, the entry and what is wrong."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import yaml

from ...fatigue import BasquinCurve
from ...params import ParameterError
from ..spectra.playback import CsvPlayback
from .spec import ACTIONS, CONDITIONS, STEP_KINDS, WAVEFORMS, EndCondition, Procedure, Step, StiffnessReference

FORCE_LIMIT = 1e7  # N: the bound every programme level is held to (as spectrum.level)
STEP_KEYS = {
    "ramp": {"level", "duration"},
    "dwell": {"level", "duration"},
    "cycles": {"waveform", "mean", "amplitude", "frequency", "count", "taper_in", "taper_out"},
    "playout": {"csv", "repeat"},
}
TOP_KEYS = {"name", "steps", "end", "sn_curve", "stiffness_reference", "unload_rate", "return_rate", "max_duration",
            "parameters", "peak_valley_compensation"}


class ProcedureError(ParameterError):
    """A procedure file is invalid; the message is one line: file, entry, what is wrong and what is allowed."""

    def __init__(self, source: str, where: str, reason: str) -> None:
        super().__init__("spectrum.procedure", f"{source}: {where}: {reason}" if where else f"{source}: {reason}")


class _Reader:
    def __init__(self, source: str, base: Path) -> None:
        self.source, self.base = source, base

    def fail(self, where: str, reason: str) -> ProcedureError:
        return ProcedureError(self.source, where, reason)

    def mapping(self, where: str, value: Any, allowed: set[str]) -> dict[str, Any]:
        if not isinstance(value, dict):
            raise self.fail(where, f"expected a mapping, got {type(value).__name__}")
        unknown = sorted(set(value) - allowed)
        if unknown:
            raise self.fail(where, f"unknown key '{unknown[0]}' (allowed: {', '.join(sorted(allowed))})")
        return value

    def number(self, where: str, value: Any, lo: float = -math.inf, hi: float = math.inf, *, above: bool = False,
               integer: bool = False) -> float:
        if isinstance(value, str):  # YAML 1.1 reads 2e7 (no dot) as a string: a person meant the number
            try:
                value = float(value)
            except ValueError:
                pass
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.fail(where, f"expected a number, got {value!r}")
        v = float(value)
        if integer and v != int(v):
            raise self.fail(where, f"expected a whole number, got {value!r}")
        if not math.isfinite(v) or v < lo or v > hi or (above and v <= lo):
            bound = f"> {lo:g}" if above else f"in [{lo:g}, {hi:g}]"
            raise self.fail(where, f"must be {bound} (got {value!r})")
        return v

    def force(self, where: str, value: Any) -> float:
        return self.number(where, value, -FORCE_LIMIT, FORCE_LIMIT)

    def condition(self, where: str, raw: Any) -> EndCondition:
        entry = self.mapping(where, raw, set(CONDITIONS) | {"action"})
        kinds = [k for k in entry if k != "action"]
        if len(kinds) != 1:
            raise self.fail(where, f"give exactly one condition ({', '.join(CONDITIONS)}), got {len(kinds)}")
        kind = kinds[0]
        action = entry.get("action", "next")
        if action not in ACTIONS:
            raise self.fail(f"{where}.action", f"unknown action {action!r} (one of {', '.join(ACTIONS)})")
        value = entry[kind]
        at = f"{where}.{kind}"
        if kind == "operator":
            if value is not True:
                raise self.fail(at, "an operator condition is 'operator: true'")
            return EndCondition(kind, 1.0, action)
        if kind in ("cycles",):
            return EndCondition(kind, self.number(at, value, 0.0, 2**53, above=True, integer=True), action)
        if kind == "time":
            return EndCondition(kind, self.number(at, value, 0.0, above=True), action)
        if kind in ("force_above", "force_below"):
            return EndCondition(kind, self.force(at, value), action)
        if kind in ("position_above", "position_below"):
            return EndCondition(kind, self.number(at, value, -1.0, 1.0), action)
        if kind == "stiffness_drop_pct":
            return EndCondition(kind, self.number(at, value, 0.0, 100.0, above=True), action)
        return EndCondition(kind, self.number(at, value, 0.0, above=True), action)  # damage

    def conditions(self, where: str, raw: Any) -> tuple[EndCondition, ...]:
        if raw is None:
            return ()
        if not isinstance(raw, list):
            raise self.fail(where, "expected a list of conditions, e.g. [{cycles: 1000, action: next}]")
        return tuple(self.condition(f"{where}[{i}]", c) for i, c in enumerate(raw))

    def step(self, where: str, raw: Any, index: int) -> Step:
        entry = self.mapping(where, raw, set(STEP_KINDS) | {"name", "end"})
        kinds = [k for k in entry if k in STEP_KINDS]
        if len(kinds) != 1:
            raise self.fail(where, f"give exactly one of {', '.join(STEP_KINDS)} (or block), got {len(kinds)}")
        kind = kinds[0]
        at = f"{where}.{kind}"
        body = self.mapping(at, entry[kind] or {}, STEP_KEYS[kind])
        name = str(entry.get("name", f"{kind} {index + 1}"))
        end = self.conditions(f"{where}.end", entry.get("end"))
        if kind in ("ramp", "dwell"):
            level = self.force(f"{at}.level", body["level"]) if "level" in body else math.nan
            if kind == "ramp" and "level" not in body:
                raise self.fail(at, "a ramp needs its end 'level' (N)")
            duration = self.number(f"{at}.duration", body.get("duration", 0.0), 0.0, 1e9, above=kind == "ramp")
            return Step(name, kind, level=level, duration=duration, end=end)
        if kind == "cycles":
            waveform = body.get("waveform", "sine")
            if waveform not in WAVEFORMS:
                raise self.fail(f"{at}.waveform", f"unknown waveform {waveform!r} (one of {', '.join(WAVEFORMS)})")
            mean, amplitude = self.force(f"{at}.mean", body.get("mean", 0.0)), \
                self.number(f"{at}.amplitude", body.get("amplitude", 0.0), 0.0, FORCE_LIMIT)
            if abs(mean) + amplitude > FORCE_LIMIT:
                raise self.fail(at, f"mean ± amplitude must stay within ±{FORCE_LIMIT:g} N")
            ints = {k: int(self.number(f"{at}.{k}", body.get(k, 0), 0.0, 2**31 - 1, integer=True))
                    for k in ("count", "taper_in", "taper_out")}
            return Step(name, kind, waveform=waveform, mean=mean, amplitude=amplitude,
                        frequency=self.number(f"{at}.frequency", body.get("frequency", 1.0), 0.0, 1e4, above=True),
                        count=ints["count"], taper_in=ints["taper_in"], taper_out=ints["taper_out"], end=end)
        if "csv" not in body:
            raise self.fail(at, "a playout needs its 'csv' file (two columns: time s, force N)")
        path = Path(str(body["csv"]))
        path = path if path.is_absolute() else self.base / path
        try:
            history = CsvPlayback.from_file(path)
        except ParameterError as exc:
            raise self.fail(f"{at}.csv", exc.reason) from None
        lo, hi = min(history.forces), max(history.forces)
        if max(abs(lo), abs(hi)) > FORCE_LIMIT:
            raise self.fail(f"{at}.csv", f"the history reaches {max(abs(lo), abs(hi)):g} N, beyond ±{FORCE_LIMIT:g} N")
        repeat = int(self.number(f"{at}.repeat", body.get("repeat", 1), 1.0, 2**31 - 1, integer=True))
        return Step(name, kind, history=history, repeat=repeat, end=end)

    def steps(self, where: str, raw: Any, depth: int = 0) -> list[Step]:
        if not isinstance(raw, list) or not raw:
            raise self.fail(where, "expected a non-empty list of steps")
        out: list[Step] = []
        for i, entry in enumerate(raw):
            at = f"{where}[{i}]"
            if isinstance(entry, dict) and "block" in entry:
                block = self.mapping(f"{at}.block", entry["block"], {"repeat", "steps", "name"})
                if depth > 4:
                    raise self.fail(at, "blocks nest at most 5 deep")
                repeat = int(self.number(f"{at}.block.repeat", block.get("repeat", 1), 1.0, 10**7, integer=True))
                inner = self.steps(f"{at}.block.steps", block.get("steps"), depth + 1)
                if repeat * len(inner) + len(out) > 10**6:
                    raise self.fail(at, "more than a million steps once the blocks are repeated")
                out += inner * repeat
            else:
                out.append(self.step(at, entry, i))
        return out


def load_procedure(path: str | Path) -> Procedure:
    """Read and validate a procedure file (format: docs/procedures.md)."""
    path = Path(path)
    source = str(path)
    if not path.is_file():
        raise ProcedureError(source, "", "no such file")
    try:
        raw = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark is not None else ""
        raise ProcedureError(source, where, f"not valid YAML ({getattr(exc, 'problem', exc)})") from None
    r = _Reader(source, path.parent)
    top = r.mapping("", raw, TOP_KEYS)
    steps = tuple(r.steps("steps", top.get("steps")))
    end = r.conditions("end", top.get("end"))
    curve = None
    if "sn_curve" in top:
        sn = r.mapping("sn_curve", top["sn_curve"], {"strength_coefficient", "exponent"})
        try:
            curve = BasquinCurve(r.number("sn_curve.strength_coefficient", sn.get("strength_coefficient")),
                                 r.number("sn_curve.exponent", sn.get("exponent")))
        except ValueError as exc:
            if isinstance(exc, ProcedureError):
                raise
            raise r.fail("sn_curve", str(exc)) from None
    _check_continuity(r, steps)
    used = {c.kind for c in end} | {c.kind for s in steps for c in s.end}
    if "damage" in used and curve is None:
        raise r.fail("end", "a damage condition needs the procedure's sn_curve {strength_coefficient, exponent}")
    ref = StiffnessReference()
    if "stiffness_reference" in top:
        sr = r.mapping("stiffness_reference", top["stiffness_reference"], {"skip", "cycles"})
        ref = StiffnessReference(int(r.number("stiffness_reference.skip", sr.get("skip", ref.skip), 0, 10**9,
                                              integer=True)),
                                 int(r.number("stiffness_reference.cycles", sr.get("cycles", ref.cycles), 1, 10**9,
                                              integer=True)))
    pvc = 0.0
    if "peak_valley_compensation" in top:
        block = r.mapping("peak_valley_compensation", top["peak_valley_compensation"], {"gain"})
        pvc = r.number("peak_valley_compensation.gain", block.get("gain", 0.7), 0.0, 1.0, above=True)
    params = top.get("parameters") or {}
    if not isinstance(params, dict) or not all(isinstance(k, str) for k in params):
        raise r.fail("parameters", "expected a mapping of parameter names to values")
    if any(k.startswith("spectrum.") for k in params):
        raise r.fail("parameters", "the procedure is the programme: spectrum.* cannot be set here")
    return Procedure(
        name=str(top.get("name", path.stem)), steps=steps, end=end, sn_curve=curve, stiffness_reference=ref,
        unload_rate=r.number("unload_rate", top.get("unload_rate", 5000.0), 0.0, 1e9, above=True),
        return_rate=r.number("return_rate", top.get("return_rate", 2000.0), 0.0, 1e9, above=True),
        max_duration=r.number("max_duration", top.get("max_duration", 3600.0), 0.0, 1e9, above=True),
        peak_valley_gain=pvc,
        parameters=dict(params), source=source)


def _check_continuity(r: _Reader, steps: tuple[Step, ...]) -> None:
    """A cycles or playout step starts where the step before ended (a ramp between them otherwise); a dwell at a
    new level is a step of F_r, which the command filter shapes."""
    level = 0.0
    for i, step in enumerate(steps):
        first = step.start_level(level)
        if step.kind in ("cycles", "playout") and abs(first - level) > 1e-6 * max(1.0, abs(level)):
            raise r.fail(f"step {i + 1} ({step.name})", f"starts at {first:g} N but the step before ends at "
                         f"{level:g} N: put a ramp to {first:g} N before it (or a taper_in)")
        level = step.end_level(level)
