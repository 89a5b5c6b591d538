"""The paper's force law: position-based impedance control with fixed or variable damping, eqs. (28)-(31), (38)-(39).

    x_r = F_r / K_m_hat + x_e_hat                                    (31)
    F_E = F_r - F_1 = m_d e'' + B_d e' + K_d e,    e = x_c - x_r      (28)
    fixed:     B_d = impedance.damping
    variable:  B_d = B_i + f_x(F_E') B_h exp(-F_E^2 / sigma),  f_x = [|F_E'| > D_max]   (38), (39), E14

e is integrated semi-implicitly (damping term implicit), which is stable for any B_d at any period (B_h/m_d =
4000 1/s would make explicit Euler unstable above 0.5 ms). The raw position command x_r + e goes to the inner
loop's command filter. F_E' is a first-order filtered difference of F_E (``error_rate_time_constant``). A change
of B_d changes only e'', so switching between fixed and variable damping, or their values, does not step the
command.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar

from .damping import damping_law
from .law import ImpedanceState, LawInput, OuterOutput

if TYPE_CHECKING:
    from ...params import OuterParams


class PaperImpedance:
    """``outer.damping_mode`` fixed or variable; eq. (34) is what ``estimator.method`` auto means."""

    name: ClassVar[str] = "paper"
    estimator = "gradient"
    reference_feedforward = False
    approach_guard = True

    def __init__(self, params: OuterParams) -> None:
        self.params = params
        self.damping = damping_law(params.damping_mode)
        self._rate_threshold = 0.0  # variable: D_max in units of the derivative's noise (set per step)
        self._x_r_prev: float | None = None  # x_r at the previous sample (None: not started)
        self._rebase = False  # re-initialise e from the last command at the next step

    def set_params(self, params: OuterParams) -> None:
        self.params = params
        self.damping = damping_law(params.damping_mode)

    def resume(self) -> None:
        self._rebase = True

    def back_calculate(self, dt: float, command: float, previous: float, reference_position: float,
                       impedance: ImpedanceState) -> None:
        """The impedance state follows the limited command, so the law takes over from where the command is
        when the approach protection lets go."""
        impedance.e, impedance.e_dot = command - reference_position, (command - previous) / dt

    def step(self, x: LawInput, impedance: ImpedanceState) -> OuterOutput:
        p, dt, est = self.params, x.dt, x.estimate
        f_r = x.reference[0]
        x_r = f_r / est.stiffness + est.contact_position
        started = self._initialise(x_r, x.position, est.in_contact, x.last_command, impedance)
        f_e = f_r - x.force
        tau, self._rate_threshold = self.damping.rate_filter(p, x.force_noise, dt)
        rate = impedance.filter_rate(dt, f_e, tau)
        b_d = self.damping.damping(p, f_e, rate, self._rate_threshold)
        if not started:  # the sample that (re)initialised e is given out as it is
            m = p.impedance.mass
            impedance.e_dot = (impedance.e_dot + dt * (f_e - p.impedance.stiffness * impedance.e) / m) / (
                1.0 + dt * b_d / m)
            impedance.e += dt * impedance.e_dot
        return OuterOutput(x_r + impedance.e, x_r, f_r, f_e, rate, b_d, est.stiffness, est.contact_position,
                           est.in_contact)

    def _initialise(self, x_r: float, position: float, in_contact: bool, last_command: float | None,
                    impedance: ImpedanceState) -> bool:
        """Bumpless start of (28) (``initial_state: measured``): at the first sample e = x_p - x_r and e' = 0, so
        the raw command x_r + e starts at the piston; after a reset e restarts from the last command; out of
        contact a change of x_r (an estimate or reference jump) is absorbed by e, so the command never steps.
        ``reference`` keeps e(0) = 0: the command jumps to x_r at t = 0. True when e was (re)initialised."""
        started = False
        if self.params.initial_state == "measured":
            if self._x_r_prev is None:
                impedance.e, impedance.e_dot, started = position - x_r, 0.0, True
            elif self._rebase and last_command is not None:
                impedance.e, impedance.e_dot, started = last_command - x_r, 0.0, True
            elif not in_contact:
                impedance.e -= x_r - self._x_r_prev
        self._rebase = False
        self._x_r_prev = x_r
        return started
