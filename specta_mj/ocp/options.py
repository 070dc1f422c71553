"""Options of the energy-optimal control problem (spec section 5)."""

from __future__ import annotations

from dataclasses import asdict, dataclass

from specta_mj import validate as v
from specta_mj.exceptions import ConfigError

METHODS = ("bnb", "bonmin")


@dataclass(frozen=True, kw_only=True)
class SolveOptions:
    """How to pose and solve the OCP."""

    N1: int = 250
    """Number of time points over the task (Crank-Nicolson intervals = N1 - 1)."""
    N2: int = 8
    """Number of equal lock-state segments (the lock state may change N2 times)."""
    hysteresis: float | None = 0.0
    """Spring hysteresis fraction applied to every spring (0.1 = 10 %); None: each spring's
    own data value."""
    rising_region: bool = False
    """True: a spring may use its rising region (wind from 0, torque ramps up); False: only
    the flat region (the spring is pre-wound to the end of its rising region)."""
    units: tuple[str, ...] | None = None
    """Names of the CT units the optimiser may recruit; None: all. The others stay locked."""
    recuperation: bool = True
    """True: negative electrical power is recuperated and counts negative; False: it is
    clamped at zero in the objective (no recuperation)."""
    eta_out: float | None = None
    """Override of the output gearbox efficiency; None: the design's."""
    method: str = "bnb"
    """``"bnb"``: branch and bound over mode sequences, each leaf a fixed-schedule NLP
    (IPOPT); ``"bonmin"``: casadi's bonmin on the MINLP."""
    eps_power_W: float = 1e-2
    """Smoothing of the efficiency direction switch, ``tanh(P / eps)`` [W]."""
    eps_rate_rad_s: float = 1e-2
    """Smoothing of sign(d theta/dt) in the spring hysteresis [rad/s]."""
    tol: float = 1e-8
    """IPOPT tolerance."""
    polish: bool = False
    """Re-solve the joint NLP of the chosen schedule from the assembled unit solutions and keep
    it when better (another local optimum of the mildly non-convex smoothed problem; about
    0.05 % seen). Always done for bonmin's schedule and with a rising region."""
    max_nlps: int | None = None
    """Budget of unit NLPs for the schedule search; None: search until proven optimal. When
    the budget runs out the best schedule found is returned with status ``"suboptimal"`` and
    its gap to the lower bound (``totals["bound_gap_J"]``)."""
    gap_J: float = 0.01
    """Branch-and-bound optimality gap per CT unit: a unit's schedule is accepted once no
    untried schedule's lower bound is more than this below it [J]."""

    def __post_init__(self) -> None:
        if not isinstance(self.N1, int) or self.N1 < 10:
            raise ConfigError("N1", self.N1, "an integer >= 10")
        if not isinstance(self.N2, int) or not 1 <= self.N2 <= min(32, self.N1 - 1):
            raise ConfigError("N2", self.N2, f"an integer in [1, {min(32, self.N1 - 1)}]")
        if self.hysteresis is not None:
            v.in_range("hysteresis", self.hysteresis, 0.0, 0.99)
        if self.eta_out is not None:
            v.efficiency("eta_out", self.eta_out)
        if self.method not in METHODS:
            raise ConfigError("method", self.method, "one of " + ", ".join(METHODS))
        v.positive("eps_power_W", self.eps_power_W)
        v.positive("eps_rate_rad_s", self.eps_rate_rad_s)
        v.positive("tol", self.tol)
        v.non_negative("gap_J", self.gap_J)
        if self.max_nlps is not None and (not isinstance(self.max_nlps, int) or self.max_nlps < 1):
            raise ConfigError("max_nlps", self.max_nlps, "an integer >= 1 or None")

    def as_dict(self) -> dict:
        """JSON-ready dict."""
        d = asdict(self)
        d["units"] = list(self.units) if self.units is not None else None
        return d
