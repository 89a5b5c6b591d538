"""What a force law is: the interface the force-loop shell (core.control.force.controller) drives.

A ``ForceLaw`` turns one sample, already tared and with the environment estimate of this sample, into the raw
position command x_c for the inner loop's command filter. The shell owns everything around it (tare, contact,
the pre-test zero, the test phases, the estimator, the approach protection, safety holds and unloads) and calls
the law only while the test runs (phases approach, contact, static_hold, unload). The impedance state e, e' of
eq. (28) and the filtered F_E' are one ``ImpedanceState`` the shell hands from law to law, so a live switch of
law does not step the command; a new law starts from the measured piston position, as at the start of a run.
The laws: ``paper`` (fixed, variable: eqs. 28-31, 38-39) and ``scheduled`` (ours).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar, Protocol

if TYPE_CHECKING:
    from ...params import OuterParams
    from ..spectra import LoadSpectrum
    from .estimator import EnvironmentEstimate
    from .phases import PhaseState


@dataclass(slots=True)
class OuterOutput:
    """What the outer loop produces at one sample."""

    position_command: float  # raw x_c = x_r + e, m
    reference_position: float  # x_r, m
    force_reference: float  # F_r, N
    force_error: float  # F_E, N
    force_error_rate: float  # F_E', N/s
    damping: float  # B_d in use, N s/m
    stiffness: float  # K_m_hat, N/m
    contact_position: float  # x_e_hat, m
    in_contact: bool
    feedforward: tuple[float, float, float] = (0.0, 0.0, 0.0)  # r1, r2, r3: derivatives fed to the command filter
    force: float = 0.0  # the tared F_1 the loop used, N
    force_noise: float = 0.0  # sigma_F measured by the tare, N


@dataclass(slots=True)
class ImpedanceState:
    """e, e' of eq. (28) and the filtered force-error rate F_E' (with the F_E it was differenced from)."""

    e: float = 0.0  # m
    e_dot: float = 0.0  # m/s
    error_rate: float = 0.0  # F_E', N/s
    previous_error: float | None = None  # F_E at the previous sample, N

    def filter_rate(self, dt: float, force_error: float, time_constant: float) -> float:
        """F_E' as a first-order filtered difference of F_E with time constant ``time_constant``."""
        if self.previous_error is None:
            self.previous_error = force_error
        raw = (force_error - self.previous_error) / dt
        self.previous_error = force_error
        self.error_rate += (raw - self.error_rate) * (dt / (time_constant + dt))
        return self.error_rate


@dataclass(slots=True)
class LawInput:
    """One sample as the shell gives it to a law."""

    dt: float  # s
    t: float  # bench time, s
    position: float  # x_p, m
    force: float  # tared F_1, N
    force_noise: float  # sigma_F, N
    reference: tuple[float, float, float, float]  # F_r and its derivatives (zeros where not fed forward)
    estimate: EnvironmentEstimate  # K_m_hat, x_e_hat, contact (eq. 34 or RLS)
    contact_level: float  # the force beyond which the contact detector judges contact, N
    unloading: bool  # a safety unload is under way
    last_command: float | None  # the position command given out at the previous sample, m
    phase: PhaseState  # the test phase (core.control.force.phases)
    programme: LoadSpectrum


class ForceLaw(Protocol):
    """A force law: ``step`` gives this sample's output; its own state lives in the object."""

    name: ClassVar[str]  # the family: paper, scheduled
    estimator: str  # what estimator.method auto means with this law
    reference_feedforward: bool  # the programme's derivatives are given to it
    approach_guard: bool  # the shell's approach protection of the paper's laws applies

    def set_params(self, params: OuterParams) -> None: ...

    def step(self, x: LawInput, impedance: ImpedanceState) -> OuterOutput: ...

    def resume(self) -> None:
        """A safety action was cleared: continue bumplessly from the command in force."""

    def back_calculate(self, dt: float, command: float, previous: float, reference_position: float,
                       impedance: ImpedanceState) -> None:
        """The shell limited the command: the law's state follows the limited command."""
