"""`bag params BAG`: the run's parameters (from its manifest) as a params file that `simulate` and every node
load, so a recorded run can be re-simulated. Live changes are listed in the file's header; they are not
replayed (the file holds the start values)."""

from __future__ import annotations

from pathlib import Path

from ..paramsfile import params_yaml
from .reader import open_bag
from .run_config import config_from_manifest, parameter_changes


def params_file_of(bag: Path) -> tuple[str, int]:
    """(params-file text, number of live changes) of a bag with a run manifest."""
    contents = open_bag(bag, topics={"/rig/run_manifest", "/parameter_events"})
    config = config_from_manifest(contents.manifest)
    changes = parameter_changes(contents)
    m = contents.manifest
    head = [f"# parameters of the run in {bag} (source {m.get('source')}, pacing {m.get('pacing')}, "
            f"git {m.get('git_revision')})", "# re-simulate: hydraulic-loading simulate THIS_FILE"]
    if changes:
        head.append(f"# {len(changes)} live change(s) were recorded; they are NOT replayed (start values below):")
        head += [f"#   t = {c['time_s']:.4f} s  {c['node']}  {c['name']} = {c['value']!r}" for c in changes]
    else:
        head.append("# no live parameter change was recorded: the file reproduces the run")
    body = params_yaml("/**", {"use_sim_time": True, **config.flat()})
    return "\n".join(head) + "\n" + body, len(changes)
