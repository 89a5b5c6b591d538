"""The one factory of the position laws: backstepping (eqs. 18-25) or classical (ours)."""

from __future__ import annotations

from ...params import InnerParams, NominalParams
from .backstepping import BacksteppingController
from .classical import ClassicalPositionController
from .law import PositionLaw


def build_position_controller(params: InnerParams, period: float, nominal: NominalParams | None = None) -> PositionLaw:
    """The position law ``params.law`` names (resolved once; core.control.position.classical for ``classical``), on
    the nominal model ``nominal`` (default: the code's)."""
    if params.resolved_law == "classical":
        return ClassicalPositionController(params, period, nominal)
    return BacksteppingController(params, nominal)
