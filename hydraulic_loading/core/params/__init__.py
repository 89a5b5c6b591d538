"""Parameter sets of the rig and its controllers: one frozen dataclass per part.

Each field carries its description, SI unit and valid range as dataclass metadata. That metadata is
the single source for scenario-YAML validation, ROS ``ParameterDescriptor`` s and the README tables.
Symbols and equation numbers refer to the seed paper (``shared/paper``); ERRATA items are cited as E<n>.
The parameter sets import nothing of the rig but ``core.schema``: every other layer imports them.
"""

from ..schema import ParameterError, get_leaf, group, leaves, param, replace_leaves
from .bench import PLANT_FAULTS, SENSOR_FAULTS, FaultParams, PlantParams, SensorParams, ValveParams, series_stiffness
from .checks import RENAMED, choices_of, coerce, cross_check, describe, renamed
from .control import ClassicalParams, EstimatorParams, InnerParams, NominalParams, ObserverParams, SpectrumParams
from .force import (
    HarmonicParams,
    HoldParams,
    ImpedanceParams,
    OuterParams,
    ScheduledParams,
    TareParams,
    VariableDampingParams,
)
from .run import RunParams
from .safety import ACTION_CHOICES, ACTIONS, SEVERITY, SafetyAction, SafetyParams

__all__ = [
    "ACTIONS",
    "ACTION_CHOICES",
    "PLANT_FAULTS",
    "RENAMED",
    "SENSOR_FAULTS",
    "SEVERITY",
    "ClassicalParams",
    "EstimatorParams",
    "FaultParams",
    "HarmonicParams",
    "HoldParams",
    "ImpedanceParams",
    "InnerParams",
    "NominalParams",
    "ObserverParams",
    "OuterParams",
    "ParameterError",
    "PlantParams",
    "RunParams",
    "SafetyAction",
    "SafetyParams",
    "ScheduledParams",
    "SensorParams",
    "SpectrumParams",
    "TareParams",
    "ValveParams",
    "VariableDampingParams",
    "choices_of",
    "coerce",
    "cross_check",
    "describe",
    "get_leaf",
    "group",
    "leaves",
    "param",
    "renamed",
    "replace_leaves",
    "series_stiffness",
]
