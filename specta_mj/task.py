"""The pendulum task of spec section 3: rise, oscillate, return; C2, at rest at both ends.

The trajectory is the reconstruction of spec 3.1 (the source gives no formula):

.. math::  \\theta = \\theta_{level}\\, s_5(t/15) \\;\\to\\; \\theta_{level} +
           \\Delta\\theta\\, e(\\tau) \\sin(2\\pi f \\tau) \\;\\to\\;
           \\theta_{level} (1 - s_5((t-35)/15)),\\quad s_5 = 10x^3 - 15x^4 + 6x^5

with the envelope :math:`e = s_5(\\tau/t_b)\\, s_5((T_{osc}-\\tau)/t_b)`, :math:`t_b = 1/(4f)`.
Velocities and accelerations are the exact derivatives.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from specta_mj import validate as v
from specta_mj.exceptions import ConfigError
from specta_mj.parts import LoadCfg

THETA_LEVEL_RANGE_DEG = (0.0, 180.0)
"""Allowed mean angle of the oscillation [deg]."""
DTHETA_RANGE_DEG = (0.0, 90.0)
"""Allowed oscillation amplitude [deg]."""


def _s5(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Quintic smoothstep and its first two derivatives in x, clamped to [0, 1]."""
    x = np.asarray(x, dtype=float)
    inside = (x > 0) & (x < 1)
    xc = np.clip(x, 0.0, 1.0)
    s = 10 * xc**3 - 15 * xc**4 + 6 * xc**5
    ds = np.where(inside, 30 * xc**2 - 60 * xc**3 + 30 * xc**4, 0.0)
    dds = np.where(inside, 60 * xc - 180 * xc**2 + 120 * xc**3, 0.0)
    return s, ds, dds


@dataclass(frozen=True)
class TaskProfile:
    """The reference trajectory sampled on a time grid (all arrays of shape (N,))."""

    t: np.ndarray
    """Time [s]."""
    theta: np.ndarray
    """Link angle [rad]."""
    omega: np.ndarray
    """Link speed [rad/s]."""
    alpha: np.ndarray
    """Link acceleration [rad/s^2]."""
    torque: np.ndarray
    """Torque the actuator must apply to the link, ``J a + nu w + MgL sin(theta)`` [N m]."""


@dataclass(frozen=True, kw_only=True)
class TaskCfg:
    """The pendulum task: load plus trajectory parameters (spec 3 and 3.1)."""

    theta_level_deg: float = 70.0
    """Mean angle of the oscillation phase [deg]."""
    dtheta_deg: float = 10.0
    """Oscillation amplitude [deg]."""
    load: LoadCfg = field(default_factory=LoadCfg)
    """The link being moved."""
    freq_hz: float = 0.15
    """Oscillation frequency [Hz] (0.15: three periods in 20 s)."""
    t_rise: float = 15.0
    """Duration of the rise [s]."""
    t_osc: float = 20.0
    """Duration of the oscillation [s]."""
    t_return: float = 15.0
    """Duration of the return to 0 [s]."""

    def __post_init__(self) -> None:
        v.in_range("theta_level", self.theta_level_deg, *THETA_LEVEL_RANGE_DEG, unit="deg")
        v.in_range("dtheta", self.dtheta_deg, *DTHETA_RANGE_DEG, unit="deg")
        v.positive("freq_hz", self.freq_hz)
        for name in ("t_rise", "t_osc", "t_return"):
            v.positive(name, getattr(self, name))
        if 2 * self.t_blend > self.t_osc:
            raise ConfigError(
                "freq_hz", self.freq_hz, f">= {1 / (2 * self.t_osc):g} Hz (envelope fits t_osc)"
            )

    @property
    def duration(self) -> float:
        """Total task duration [s]."""
        return self.t_rise + self.t_osc + self.t_return

    @property
    def t_blend(self) -> float:
        """Envelope fade time, a quarter period [s]."""
        return 1.0 / (4.0 * self.freq_hz)

    def grid(self, n_points: int) -> np.ndarray:
        """Uniform time grid of ``n_points`` over the task [s]."""
        if n_points < 3:
            raise ConfigError("N1", n_points, "an integer >= 3")
        return np.linspace(0.0, self.duration, int(n_points))

    def profile(self, t: np.ndarray) -> TaskProfile:
        """Sample angle, speed, acceleration and required link torque at times ``t``."""
        t = np.asarray(t, dtype=float)
        th_l = math.radians(self.theta_level_deg)
        dth = math.radians(self.dtheta_deg)
        theta = np.zeros_like(t)
        omega = np.zeros_like(t)
        alpha = np.zeros_like(t)

        rise = t < self.t_rise
        s, ds, dds = _s5(t[rise] / self.t_rise)
        theta[rise] = th_l * s
        omega[rise] = th_l * ds / self.t_rise
        alpha[rise] = th_l * dds / self.t_rise**2

        t_ret0 = self.t_rise + self.t_osc
        osc = (~rise) & (t < t_ret0)
        tau = t[osc] - self.t_rise
        tb = self.t_blend
        a, da, dda = _s5(tau / tb)
        b, db, ddb = _s5((self.t_osc - tau) / tb)
        da, dda = da / tb, dda / tb**2
        db, ddb = -db / tb, ddb / tb**2
        e = a * b
        de = da * b + a * db
        dde = dda * b + 2 * da * db + a * ddb
        w = 2 * math.pi * self.freq_hz
        sn, cs = np.sin(w * tau), np.cos(w * tau)
        theta[osc] = th_l + dth * e * sn
        omega[osc] = dth * (de * sn + e * w * cs)
        alpha[osc] = dth * (dde * sn + 2 * de * w * cs - e * w**2 * sn)

        ret = t >= t_ret0
        s, ds, dds = _s5((t[ret] - t_ret0) / self.t_return)
        theta[ret] = th_l * (1 - s)
        omega[ret] = -th_l * ds / self.t_return
        alpha[ret] = -th_l * dds / self.t_return**2

        ld = self.load
        torque = ld.J_out * alpha + ld.nu_out * omega + ld.MgL * np.sin(theta)
        return TaskProfile(t=t, theta=theta, omega=omega, alpha=alpha, torque=torque)
