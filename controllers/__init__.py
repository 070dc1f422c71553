"""Control laws for the co-simulation: a small interface and the bench's default controller.

A controller turns a solution into a :class:`~controllers.base.ControlPlan`: per motor a
feedforward current and, optionally, a reference angle/speed with PD gains at the motor
shaft; and the lock schedule. The co-simulation realises each motor's driver natively in
MuJoCo (``force = k_t I_ff + kp (theta_ref - theta) + kv (w_ref - w)``, clamped to the
current and voltage limits), so the inner loop stays in C. Add your own by subclassing
:class:`~controllers.base.Controller`.
"""

from controllers.base import ControlContext, Controller, ControlPlan, MotorPlan
from controllers.ocp_tracking import OcpTracking, OcpTrackingCfg

__all__ = [
    "ControlContext",
    "ControlPlan",
    "Controller",
    "MotorPlan",
    "OcpTracking",
    "OcpTrackingCfg",
]
