"""RBF neural-network state observer, eqs. (13)-(17) with ERRATA 5-6.

    x1_hat' = x2_hat + omega_1 l0   e            e = x_p - x1_hat (the measured position error)
    x2_hat' = x3_hat + omega_2 l0^2 e            (E5: l0^2, not l0^-2)
    x3_hat' = f(x_hat) + p_1 U + omega_3 l0^3 e  (E5: l0^3)
    W'      = eta_1 h(x_hat) e - rho_1 |e| W     (17)

f(x_hat) estimates beta^T psi_1 + Delta_1. We write it as a nominal model plus the network,
f = -beta_nom^T [x2_hat, x3_hat] + W^T h(x2_hat, x3_hat): the network learns what the nominal
model misses (contact stiffness, leakage of the load, the disturbance). Without the nominal part
the network would have to represent beta_1 x_2 ~ 3e5 m/s^3 at 1 m/s; a high-gain observer with
l0 = 1000 leaves a static velocity error of 3 d / l0^2 for an unmodelled d, i.e. ~1 m/s.

Network (E6): Gaussian nodes on a ``nodes_per_axis`` x ``nodes_per_axis`` grid over velocity
(+-velocity_range) and acceleration (+-acceleration_range), widths equal to the grid spacing, so
neighbouring nodes overlap at exp(-1/2). The learning loop is an integral action on e feeding x3';
with the error polynomial s^4 + 3 l0 s^3 + 3 l0^2 s^2 + l0^3 s + eta |h|^2 Routh-Hurwitz needs
eta |h|^2 < (8/9) l0^4, so eta_1 = learning_rate_scale * l0^4 (default 0.05) keeps |h|^2 <= ~3 far
inside that limit while the micrometre-sized e still moves the weights at useful speed.

Discretisation (a sampled-data design, exact at any period): the linear part, the nominal model
x' = A x + B (W^T h + p_1 U) with A = [[0, 1, 0], [0, 0, 1], [0, -beta_1, -beta_2]], is held over the period
(zero-order hold: Phi = exp(A T), Gamma), and the output injection L_d places the error poles of
Phi - L_d C at z_i = exp(s_i T), where s_i are the continuous error poles of eq. (13) with the gains above:

    x_hat(k+1) = Phi x_hat(k) + Gamma (W^T h + p_1 U) + L_d e(k)

As T -> 0 this is the forward-Euler step of (13) (Phi ~ I + A T, Gamma ~ B T, L_d ~ L T); unlike Euler it keeps
the error poles inside the unit circle at any period (Euler leaves it above l_0 T ~ 0.2 with the hydraulic
resonance in the model: l_0 250 at 1 ms is |z| 1.07). The weights (17) integrate by Euler at the period; they
use the newest position sample and the load-flow input U applied over the period that just ended.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from operator import mul

from ...params import NominalParams, ObserverParams
from .discrete import observer_gain, zoh


def discrete_observer(params: ObserverParams, nominal: NominalParams, period: float,
                      ) -> tuple[list[list[float]], list[float], list[float]]:
    """(Phi, Gamma, L_d) of the sampled-data observer for ``period`` (module docstring)."""
    import numpy as np

    l0 = params.bandwidth
    gains = np.array([params.omega_1 * l0, params.omega_2 * l0 * l0, params.omega_3 * l0**3])
    a = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, -nominal.beta_1, -nominal.beta_2]])
    c = np.array([[1.0, 0.0, 0.0]])
    poles = np.exp(np.linalg.eigvals(a - np.outer(gains, c)) * period)
    phi, gamma = zoh(a, np.array([[0.0], [0.0], [1.0]]), period)
    return phi.tolist(), gamma.ravel().tolist(), observer_gain(phi, c, poles).tolist()


class ObserverInputError(ValueError):
    """The observer was given a non-finite input."""


@dataclass(slots=True)
class StateEstimate:
    """Observer output at one sample."""

    position: float  # x1_hat, m
    velocity: float  # x2_hat, m/s
    acceleration: float  # x3_hat, m/s^2


def load_flow_input(u: float, load_pressure: float, supply_pressure: float) -> float:
    """U = u sqrt(P_s - sign(u) P_L), eq. (7); the root's argument floored at zero."""
    arg = supply_pressure - load_pressure if u >= 0.0 else supply_pressure + load_pressure
    return u * math.sqrt(arg) if arg > 0.0 else 0.0


class RBFObserver:
    """The observer; ``step(dt, position, flow_input)`` advances it one control period."""

    def __init__(self, params: ObserverParams, nominal: NominalParams | None = None,
                 initial_position: float = 0.0) -> None:
        self.params = params
        self.nominal = nominal or NominalParams()
        self.x1 = initial_position
        self.x2 = 0.0
        self.x3 = 0.0
        n = params.nodes_per_axis
        self.weights = [0.0] * (n * n)
        self._configure()

    def _configure(self) -> None:
        p = self.params
        n = p.nodes_per_axis
        if n * n != len(self.weights):
            self.weights = [0.0] * (n * n)

        def axis(r: float) -> list[float]:
            return [0.0] if n == 1 else [-r + 2.0 * r * i / (n - 1) for i in range(n)]

        self._v_centres, self._a_centres = axis(p.velocity_range), axis(p.acceleration_range)
        wv = 2.0 * p.velocity_range / max(n - 1, 1)
        wa = 2.0 * p.acceleration_range / max(n - 1, 1)
        self._inv_v = 1.0 / (2.0 * wv * wv)
        self._inv_a = 1.0 / (2.0 * wa * wa)
        l0 = p.bandwidth
        self._eta = p.learning_rate_scale * l0**4
        self._period = -1.0  # the discrete observer is designed at the first step's period

    def set_params(self, params: ObserverParams) -> None:
        """New parameters, applied at the next step; the state and weights are kept."""
        self.params = params
        self._configure()

    def set_nominal(self, nominal: NominalParams) -> None:
        """A new nominal model (model 7), applied at the next step; the state and weights are kept."""
        self.nominal = nominal
        self._period = -1.0  # redesigned at the next step

    def basis(self, v: float, a: float) -> list[float]:
        """h(x_hat): Gaussian node outputs at velocity v, acceleration a."""
        # separable: exp(-dv^2/2wv^2 - da^2/2wa^2) = exp(-dv^2/2wv^2) exp(-da^2/2wa^2), 2n exps not n^2
        exp, iv, ia = math.exp, self._inv_v, self._inv_a
        ev = [exp(-(v - c) * (v - c) * iv) for c in self._v_centres]
        ea = [exp(-(a - c) * (a - c) * ia) for c in self._a_centres]
        return [x * y for x in ev for y in ea]

    def design(self, dt: float) -> None:
        """The sampled-data matrices for period ``dt`` (computed at the first step of a new period otherwise)."""
        if dt != self._period:
            self._phi, self._gamma, self._gain = discrete_observer(self.params, self.nominal, dt)
            self._period = dt

    def predict(self, dt: float, flow_input: float) -> None:
        """One period without a measurement (a sample the controller never got): the model alone, x_hat(k+1) =
        Phi x_hat(k) + Gamma (W^T h + p_1 U); the weights hold."""
        self.design(dt)
        nn = sum(map(mul, self.weights, self.basis(self.x2, self.x3)))
        drive = nn + self.nominal.input_gain * flow_input
        x = (self.x1, self.x2, self.x3)
        self.x1, self.x2, self.x3 = (sum(a * xi for a, xi in zip(row, x, strict=True)) + g * drive
                                     for row, g in zip(self._phi, self._gamma, strict=True))

    def step(self, dt: float, position: float, flow_input: float) -> StateEstimate:
        """Advance one period with the newest position sample and the U applied over it."""
        if not (math.isfinite(position) and math.isfinite(flow_input)):
            raise ObserverInputError(f"non-finite observer input: position={position!r}, U={flow_input!r}")
        p = self.params
        e = position - self.x1
        h = self.basis(self.x2, self.x3)
        w = self.weights
        nn = sum(map(mul, w, h))  # len(w) == len(h) == nodes_per_axis^2 by construction
        if dt != self._period:
            self.design(dt)
        (a11, a12, a13), (a21, a22, a23), (a31, a32, a33) = self._phi
        b1, b2, b3 = self._gamma
        l1, l2, l3 = self._gain
        x1_, x2_, x3_ = self.x1, self.x2, self.x3
        drive = nn + self.nominal.input_gain * flow_input
        x1 = a11 * x1_ + a12 * x2_ + a13 * x3_ + b1 * drive + l1 * e
        x2 = a21 * x1_ + a22 * x2_ + a23 * x3_ + b2 * drive + l2 * e
        x3 = a31 * x1_ + a32 * x2_ + a33 * x3_ + b3 * drive + l3 * e
        ge = dt * self._eta * e
        leak = dt * p.leakage_rate * abs(e)
        self.weights = [wi + ge * hi - leak * wi for wi, hi in zip(w, h, strict=True)]
        self.x1, self.x2, self.x3 = x1, x2, x3
        return StateEstimate(x1, x2, x3)

