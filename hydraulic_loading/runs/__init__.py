"""Runs of the rig, each with typed keyword arguments and a RigConfig: offline (core.loop in one process),
on the node graph (launch: domains, children, supervision; graph: a scenario on the nodes), the fault
matrix, the frequency-response test, parameter sweeps. The paper comparison's runners are in paper.py."""
