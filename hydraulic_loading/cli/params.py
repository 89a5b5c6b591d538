"""param and reset: the live rig's parameters and its latched safety action, as ros2 param does."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ..jsonio import dumps
from .common import CliError


def cmd_param(args: argparse.Namespace) -> int:
    """What ``ros2 param list|get|describe|set|dump|load`` print, through the same services."""
    from ..ros.param_tool import ParamClient, ParamToolError

    nodes = [args.node] if args.node else ["bench_simulator", "impedance_controller", "position_controller",
                                           "rbf_observer", "bag_recorder"]
    optional = set() if args.node else {"bag_recorder"}  # `param list` of a rig that records: every node
    if args.action != "list" and not args.node:
        raise CliError(f"param {args.action} needs NODE")
    need = {"get": "NAME", "describe": "NAME", "set": "NAME and VALUE", "load": "FILE"}.get(args.action)
    if need and (not args.name or (args.action == "set" and args.value is None)):
        raise CliError(f"param {args.action} needs NODE {need}")
    for node in nodes:
        try:
            client = ParamClient(node, timeout=args.timeout if node not in optional else min(args.timeout, 2.0))
        except ParamToolError as exc:
            if node in optional:
                continue
            raise CliError(str(exc)) from None
        try:
            _param_action(args, client, len(nodes) > 1)
        except ParamToolError as exc:
            raise CliError(str(exc)) from None
        finally:
            client.close()
    return 0


def _param_action(args: argparse.Namespace, client: Any, grouped: bool) -> None:
    from ..paramsfile import params_yaml
    from ..ros.param_tool import ParamToolError, format_describe, format_get, parse_value

    if args.action == "list":
        if grouped:
            print(f"{client.target}:")
        for name in client.list():
            print(f"  {name}")
    elif args.action == "get":
        values = client.get_messages([args.name])
        if not values or values[0].type == 0:
            raise CliError(f"{client.target} has no parameter '{args.name}' (list them: param list "
                           f"{client.target.rsplit('/', 1)[-1]})")
        print(dumps(client.get([args.name])[args.name]) if args.json else format_get(values[0]))
    elif args.action == "describe":
        try:
            d = client.describe([args.name])
        except ParamToolError:
            d = []
        if not d or d[0].type == 0:
            raise CliError(f"{client.target} has no parameter '{args.name}'")
        print(format_describe(d[0]))
    elif args.action == "dump":
        text = params_yaml(client.target, client.get(client.list()))
        if args.name:
            Path(args.name).write_text(text)
            print(f"wrote {args.name}", file=sys.stderr)
        else:
            print(text, end="")
    elif args.action == "load":
        from ..scenarios import parameters_of

        values = parameters_of(Path(args.name))
        read_only = {d.name for d in client.describe(list(values)) if d.read_only}
        for name in sorted(read_only):
            print(f"Skipped parameter {name} (read-only: set at start only)")
        results = client.set_many({k: v for k, v in values.items() if k not in read_only})
        for name, ok, reason in results:  # as `ros2 param load`: a refused one on stderr, the exit code stays 0
            if ok:
                print(f"Set parameter {name} successful")
            else:
                print(f"Set parameter {name} failed: {reason}", file=sys.stderr)
    else:
        ok, reason = client.set(args.name, parse_value(args.value))
        if not ok:  # as `ros2 param set`: the reason on stderr, exit code 0
            print(f"Setting parameter failed: {reason}", file=sys.stderr)
        else:
            print("Set parameter successful")


def cmd_reset(args: argparse.Namespace) -> int:
    """Clear the latched safety action: through the operator channel (the rig's user on its machine), else, with
    ``--ros`` or where the node has no channel here, the std_srvs/Trigger service (refused under the operator lock)."""
    from ..operator import OperatorError, request, socket_path
    from ..ros.param_tool import full_name

    try:
        path = socket_path(full_name(args.node))
    except OperatorError as exc:
        raise CliError(str(exc)) from None
    if not args.ros and path.exists():
        try:
            answer = request(path, {"action": "reset"}, args.timeout)
        except OperatorError as exc:
            raise CliError(str(exc)) from None
        if not answer.get("ok"):
            raise CliError(f"reset refused: {answer.get('message')}")
        print(answer.get("message"))
        return 0
    return _reset_over_ros(args)


def _channel_request(node: str, payload: dict[str, Any], timeout: float) -> dict[str, Any]:
    """One request over ``node``'s operator channel; a missing channel or a silent node is a CliError."""
    from ..operator import OperatorError, request, socket_path
    from ..ros.param_tool import full_name

    try:
        path = socket_path(full_name(node))
    except OperatorError as exc:
        raise CliError(str(exc)) from None
    if not path.exists():
        raise CliError(f"{full_name(node)} has no operator channel here ({path}): run this on the rig's machine "
                       "as the rig's user, with the rig's ROS_DOMAIN_ID")
    try:
        return request(path, payload, timeout)
    except OperatorError as exc:
        raise CliError(str(exc)) from None


def cmd_procedure(args: argparse.Namespace) -> int:
    """``procedure hold|resume|end-step``: an operator's request to the running procedure (the operator channel);
    refused (exit 1, the reason on stderr) when the procedure cannot take it now."""
    answer = _channel_request(args.node, {"action": "procedure", "request": args.request.replace("-", "_")},
                              args.timeout)
    if not answer.get("ok"):
        print(f"refused: {answer.get('message')}", file=sys.stderr)
        return 1
    print(answer.get("message"))
    return 0


def cmd_operator(args: argparse.Namespace) -> int:
    """``operator set NODE NAME VALUE``: a protection setting (safety.*) through the operator channel."""
    from ..ros.param_tool import parse_value

    answer = _channel_request(args.node, {"action": "set", "name": args.name, "value": parse_value(args.value)},
                              args.timeout)
    if not answer.get("ok"):  # as `param set`: the reason on stderr, exit code 0
        print(f"Setting parameter failed: {answer.get('message')}", file=sys.stderr)
    else:
        print("Set parameter successful")
    return 0


def _reset_over_ros(args: argparse.Namespace) -> int:
    import rclpy
    from std_srvs.srv import Trigger

    from ..ros.param_tool import full_name

    own = not rclpy.ok()
    if own:
        rclpy.init(args=[])
    node = rclpy.create_node("reset_tool")
    try:
        client = node.create_client(Trigger, f"{full_name(args.node)}/reset")
        if not client.wait_for_service(timeout_sec=args.timeout):
            raise CliError(f"{full_name(args.node)}/reset did not answer within {args.timeout:g} s; "
                           "is the rig running in this ROS_DOMAIN_ID?")
        fut = client.call_async(Trigger.Request())
        rclpy.spin_until_future_complete(node, fut, timeout_sec=args.timeout)
        if fut.result() is None:
            raise CliError("no answer from the reset service")
        if not fut.result().success:
            raise CliError(f"reset refused: {fut.result().message}")
        print(fut.result().message)
    finally:
        node.destroy_node()
        if own:
            rclpy.try_shutdown()
    return 0
