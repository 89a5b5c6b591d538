"""Servo-valve spool dynamics of the bench (issue 14).

The paper's valve is static: the flow follows the voltage within the control period. A real servo
valve's spool lags its command. Here, in voltage units (s = spool position scaled so that s = u in
steady state):

    s'' = omega_v^2 (u + u_0 - s) - 2 zeta_v omega_v s',    |s| <= u_max (the spool's stroke)
    Q_L = k_t s sqrt(P_s - sign(s) P_L)                                    eq. (5) on the spool

omega_v = 2 pi ``natural_frequency`` (inf: the static valve, s = u, the paper's and the default),
zeta_v = ``damping_ratio``, u_0 = ``null_bias`` (a spool off centre at zero command). A flapper-nozzle
valve of this size has a -90 deg frequency of 100-200 Hz, a direct-drive valve a few hundred hertz.
Hysteresis is not modelled.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .schema import param


@dataclass(frozen=True)
class ValveParams:
    """Bench servo valve (ROS parameters ``valve.*``); the defaults are the paper's static valve."""

    natural_frequency: float = param(
        math.inf, "omega_v / 2 pi, natural frequency of the spool's second-order lag (inf: static valve, the "
        "paper's)", "Hz", 1.0, math.inf)
    damping_ratio: float = param(0.7, "zeta_v, damping ratio of the spool's lag", "", 0.05, 5.0)
    null_bias: float = param(0.0, "u_0, spool offset at zero command, in command volts", "V", -5.0, 5.0)

    @property
    def static(self) -> bool:
        return math.isinf(self.natural_frequency)

    @property
    def omega(self) -> float:
        """omega_v, rad/s."""
        return 2.0 * math.pi * self.natural_frequency

    def response(self, frequency: float) -> complex:
        """s/u at ``frequency`` (Hz): the spool's frequency response (1 for the static valve)."""
        if self.static:
            return 1.0 + 0.0j
        r = frequency / self.natural_frequency
        return 1.0 / complex(1.0 - r * r, 2.0 * self.damping_ratio * r)
