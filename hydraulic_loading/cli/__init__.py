"""The ``hydraulic-loading`` command: simulate, paper, and (with ROS) run, param, record and analysis."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from ..bags.finalize import BagError
from ..contract import PACING, Pacing
from ..core.params import ParameterError
from ..runs.launch import GraphError
from ..scenarios import ScenarioError
from .bags import cmd_analyze, cmd_bag_params, cmd_bag_recover, cmd_compare
from .common import CORE_INPUT_ERRORS, DAMPING_CHOICES, CliError
from .demo import cmd_demo, cmd_freqresp
from .params import cmd_operator, cmd_param, cmd_procedure, cmd_reset
from .runs import cmd_paper, cmd_realtime, cmd_run, cmd_simulate, cmd_sweep


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="hydraulic-loading",
        description="Servo-hydraulic loading rig with compliance control: simulate, run, record, analyse.",
    )
    sub = parser.add_subparsers(dest="command", required=True)

    def run_options(p: argparse.ArgumentParser, zero: bool = True) -> None:
        p.add_argument("--damping", choices=DAMPING_CHOICES, help="damping law of the outer loop")
        p.add_argument("--sensors", metavar="PROFILE", help="sensor profile layered on the scenario: ideal, realistic "
                       "(R1), r0.5, r2 (config/sensors) or a params file")
        p.add_argument("--valve", metavar="PROFILE", help="servo-valve profile layered on the scenario: ideal (static, "
                       "the paper's), realistic (150 Hz), 100hz (config/valve) or a params file")
        p.add_argument("--tuning", metavar="PROFILE", action="append", help="controller tuning layered on the "
                       "profiles (config/tuning or a params file; repeatable): auto (the default: the tuning measured "
                       "with the --sensors and --valve profiles), none (the code defaults: the paper's), or a name")
        p.add_argument("--duration", type=float, help="simulated duration in s (default: the scenario's)")
        if zero:
            p.add_argument("--pre-test-zero", type=float, metavar="SECONDS", help="hold the rig still and zero the "
                           "load cell for this long before the programme (spectrum.start_time; the run, and the "
                           "plant's own events, move that much later; --duration stays the programme's)")
        p.add_argument("--control-period", type=float, help="control period in s (default: the scenario's)")
        p.add_argument("--procedure", metavar="FILE", help="run this test procedure (a name from config/procedures or "
                       "a YAML file, docs/procedures.md) as "
                       "the programme; the run ends with it (--duration: at most this long, default its "
                       "max_duration)")
        p.add_argument("--set", action="append", metavar="NAME=VALUE", help="override a parameter, e.g. outer.variable.range=1e5")
        p.add_argument("--json", action="store_true", help="print one JSON object instead of tables")
        p.add_argument("--out", help="write the run (bag, metrics) into this new directory")

    p = sub.add_parser("simulate", help="run a scenario offline (the whole loop in one process)")
    p.add_argument("scenario", help="scenario name from config/scenarios, or a YAML path")
    p.add_argument("--resume", metavar="DIR", help="continue a procedure from the checkpoint its run left in its --out "
                   "DIR (after a killed process or an interlock); give the same --procedure FILE")
    run_options(p)
    p.set_defaults(func=cmd_simulate)

    p = sub.add_parser("freqresp", help="stepped-sine Bode test of the position loop (margins) and the force loop")
    p.add_argument("scenario", help="scenario name from config/scenarios, or a YAML path (its bench and gains)")
    p.add_argument("--loop", choices=("position", "force", "both"), default="both")
    p.add_argument("--low", type=float, default=2.0, help="lowest test frequency in Hz (default 2)")
    p.add_argument("--high", type=float, default=300.0, help="highest test frequency in Hz (default 300; the force "
                   "loop stops at 100)")
    p.add_argument("--points", type=int, default=24, help="log-spaced test frequencies (default 24)")
    p.add_argument("--force-amplitude", type=float, default=50.0, help="force-loop sine amplitude in N (default 50)")
    p.add_argument("--jobs", type=int, help="worker processes (default: all cores)")
    p.add_argument("--ros", action="store_true", help="run the force-loop test on the node graph (composed, lockstep; "
                   "recorded as a bag with --out)")
    p.add_argument("--domain-id", type=int, help="--ros: ROS_DOMAIN_ID of the run (default: a free one in 40-99)")
    run_options(p, zero=False)
    p.set_defaults(func=cmd_freqresp)

    p = sub.add_parser("sweep", help="offline runs over a parameter grid and seeds on a process pool")
    p.add_argument("scenario", help="scenario name from config/scenarios, or a YAML path")
    p.add_argument("--grid", action="append", metavar="NAME=V1,V2,...", help="a swept parameter (repeatable: "
                   "the product of all axes is run)")
    p.add_argument("--seeds", type=int, default=1, help="runs per grid point, plant.seed 0..N-1 (default 1)")
    p.add_argument("--jobs", type=int, help="worker processes (default: all cores)")
    run_options(p)
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("demo", help="the main job: run the rig on the simulated bench and show the result")
    p.add_argument("--out", help="where to write the demo's runs and reports (default: a new folder under out/)")
    p.add_argument("--duration", type=float, default=2.0, help="sim seconds of each graph run (default 2)")
    p.set_defaults(func=cmd_demo, set=None)

    p = sub.add_parser("run", help="run a scenario on the ROS 2 node graph (four nodes, isolated domain)")
    p.add_argument("scenario", help="scenario name from config/scenarios, or a YAML path")
    p.add_argument("--pacing", choices=PACING, default=Pacing.LOCKSTEP.value)
    p.add_argument("--composed", action="store_true", help="all four nodes in one process on one executor")
    p.add_argument("--domain-id", type=int, help="ROS_DOMAIN_ID of the run (default: a free one in 40-99)")
    p.add_argument("--no-record", action="store_true", help="do not record a bag (metrics from a live collector)")
    p.add_argument("--hardware", default="simulated", metavar="NAME", help="--pacing realtime: the hardware "
                   "interface of the realtime controller (simulated, topics, or a driver's entry-point name)")
    p.add_argument("--graph", action="store_true", help="--pacing realtime: run the node graph on the wall clock "
                   "instead of the realtime controller")
    p.add_argument("--resume", metavar="DIR", help="continue a procedure from the checkpoint its run left in its --out "
                   "DIR; give the same --procedure FILE")
    run_options(p)
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("realtime", help="the realtime controller: the control stages in one fixed-rate loop on a "
                       "hardware interface (what run --pacing realtime runs)")
    p.add_argument("scenario", help="scenario name from config/scenarios, or a YAML path")
    p.add_argument("--hardware", default="simulated", metavar="NAME", help="hardware interface: simulated (the "
                   "bench on the wall clock), topics (a driver in another process), or a driver's entry-point name")
    run_options(p)
    p.set_defaults(func=cmd_realtime)

    p = sub.add_parser("param", help="list / get / describe / set / dump / load a node's parameters (`ros2 param`)")
    p.add_argument("action", choices=("list", "get", "describe", "set", "dump", "load"))
    p.add_argument("node", nargs="?", help="node name, e.g. position_controller (namespace /rig) or "
                   "/rig/position_controller (list: every rig node when left out)")
    p.add_argument("name", nargs="?", help="get / describe / set: the parameter; dump: a file to write (default: "
                   "stdout); load: the params file")
    p.add_argument("value", nargs="?", help="set: the value, typed as rcl does (3.0 double, 3 integer)")
    p.add_argument("--timeout", type=float, default=10.0)
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_param)

    p = sub.add_parser("reset", help="clear the latched safety action of a running rig (the operator channel)")
    p.add_argument("--node", default="impedance_controller")
    p.add_argument("--ros", action="store_true", help="through the ~/reset service (refused under the operator lock)")
    p.add_argument("--timeout", type=float, default=10.0)
    p.set_defaults(func=cmd_reset)

    p = sub.add_parser("operator", help="protection settings (safety.*) of a running rig through the operator channel")
    p.add_argument("action", choices=("set",))
    p.add_argument("node", help="the node holding safety.*: impedance_controller or realtime_controller")
    p.add_argument("name", help="the parameter, e.g. safety.contact_force_high")
    p.add_argument("value", help="the value, typed as rcl does (3.0 double, 3 integer)")
    p.add_argument("--timeout", type=float, default=10.0)
    p.set_defaults(func=cmd_operator)

    p = sub.add_parser("procedure", help="hold, resume or end the step of a running procedure (the operator channel)")
    p.add_argument("request", choices=("hold", "resume", "end-step"))
    p.add_argument("--node", default="impedance_controller")
    p.add_argument("--timeout", type=float, default=10.0)
    p.set_defaults(func=cmd_procedure)

    p = sub.add_parser("paper", help="the paper's four cases under both damping laws, next to Tables 2-5")
    p.add_argument("--json", action="store_true")
    p.add_argument("--out", help="write one bag per run and paper.json into this new directory")
    p.add_argument("--set", action="append", metavar="NAME=VALUE", help="override a parameter in every case")
    p.add_argument("--ros", action="store_true", help="run the cases on the node graph (recorded), not offline")
    p.add_argument("--sensors", metavar="PROFILE", help="sensor profile for every case (default: ideal, the paper's)")
    p.add_argument("--valve", metavar="PROFILE", help="servo-valve profile for every case (default: ideal, static)")
    p.add_argument("--tuning", metavar="PROFILE", action="append", help="controller tuning for every case "
                   "(default auto: the tuning measured with the profiles; none: the paper's)")
    p.set_defaults(func=cmd_paper)

    p = sub.add_parser("analyze", help="metrics, plots and report.md from a bag")
    p.add_argument("bag")
    p.add_argument("--out", help="where to write plots and report.md (default: BAG_report next to the bag)")
    p.add_argument("--sn-curve", metavar="F_F,B", help="Basquin S-N curve F_a = F_f' (2 N_f)^b for the Miner damage "
                   "of the rainflow count, e.g. 20000,-0.1 (F_f' in N)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_analyze)

    p = sub.add_parser("compare", help="metrics of several bags side by side, overlay plots")
    p.add_argument("bags", nargs="+")
    p.add_argument("--out", help="where to write compare.md and the overlays (default: compare_report next to the first)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_compare)

    p = sub.add_parser("bag", help="bag tools: recover what a killed recorder left")
    bag_sub = p.add_subparsers(dest="bag_command", required=True)
    r = bag_sub.add_parser("recover", help="turn a killed recorder's journal into a readable bag")
    r.add_argument("path", help="the bag path the recorder was writing")
    r.add_argument("--out", help="write the recovered bag here (default: PATH)")
    r.add_argument("--json", action="store_true")
    r.set_defaults(func=cmd_bag_recover)
    r = bag_sub.add_parser("params", help="the run's parameters as a params file (simulate FILE re-runs it)")
    r.add_argument("bag")
    r.add_argument("-o", "--out", help="write the params file here (default: stdout)")
    r.set_defaults(func=cmd_bag_params)
    return parser


def main(argv: list[str] | None = None) -> int:
    # network rule: DDS discovery stays on this machine unless the user says otherwise
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    profile = Path(__file__).resolve().parent.parent / "config" / "fastdds_localhost.xml"
    if profile.is_file():
        os.environ.setdefault("FASTRTPS_DEFAULT_PROFILES_FILE", str(profile))
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except (CliError, ScenarioError, ParameterError, GraphError, BagError) as exc:
        print(f"hydraulic-loading: error: {exc}", file=sys.stderr)
        return 2
    except (FloatingPointError, *CORE_INPUT_ERRORS) as exc:
        print(f"hydraulic-loading: error: the run diverged ({exc}); reduce the control period or the gains",
              file=sys.stderr)
        return 3
    except KeyboardInterrupt:
        print("hydraulic-loading: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader of our output went away (e.g. `| head`)
        return 0
    except OSError as exc:  # a full disk, a path that went away: one line, not a traceback
        where = f" '{exc.filename}'" if exc.filename else ""
        print(f"hydraulic-loading: error: cannot write{where}: {exc.strerror or exc}; free space or choose "
              "another --out", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
