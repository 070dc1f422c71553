"""The loss ledger of a rollout, computed vectorised from the per-step trace.

Every joint hangs from the world, so the mass matrix ``M`` is constant and diagonal, and
MuJoCo's semi-implicit Euler step (explicit damping) conserves, exactly,

.. math:: \\tfrac12 v_{k+1}^T M v_{k+1} - \\tfrac12 v_k^T M v_k = h\\, f_k^T \\bar v_k,
          \\qquad \\bar v_k = (v_k + v_{k+1}) / 2

for the sum ``f_k`` of all forces of step ``k``. So each force's work is ``h f_k . v_bar``
and the electrical energy ``h I (R I + k_t v_bar)`` (current held over the step). Losses use
the equations of :mod:`specta_mj.physics`. The ledger closes up to the discretisation of
gravity and spring potential (``f(q_k)`` over the step instead of the exact integral):

    electrical = Joule + friction + gearing + output gearbox + link damping + hysteresis
                 + clutch slip + drivetrain compliance + ratchet/stops
                 + d(kinetic) + d(potential) + d(spring) + residual
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from specta_mj import physics as ph
from specta_mj.parts import LoadCfg


@dataclass
class Trace:
    """Per-step arrays of a rollout (``N`` steps, states at ``N + 1`` instants)."""

    dt_s: float
    qpos: np.ndarray
    """(N + 1, nq) joint angles [rad]."""
    qvel: np.ndarray
    """(N + 1, nv) joint speeds [rad/s]."""
    actuator_force: np.ndarray
    """(N, nu) actuator forces of each step [N m]."""
    applied: np.ndarray
    """(N, nv) gearbox-efficiency torques applied by the co-simulation [N m]."""
    constraint: np.ndarray
    """(N, nv) total constraint force per DOF [N m]."""
    eq_force: np.ndarray
    """(N, neq) force of each equality row (0 while inactive) [N m]."""
    friction_force: np.ndarray
    """(N, nv) frictionloss (spring hysteresis) force per DOF [N m]."""


@dataclass(frozen=True)
class UnitIndex:
    """Where a unit lives in the model."""

    name: str
    kind: str
    motor: object
    """MotorCfg."""
    motor_dof: int
    motor_act: int
    drum_dof: int = -1
    pulley_dof: int = -1
    spring_act: int = -1
    spring: object = None
    """SpringCfg (CT units)."""
    clutch_eqs: tuple[int, ...] = ()
    """psi, gamma equality ids (CT units)."""
    gear_eqs: tuple[int, ...] = ()
    """Rigid drivetrain equalities owned by the unit (belt, gear)."""


@dataclass(frozen=True)
class ModelIndex:
    """The model facts the ledger needs."""

    units: tuple[UnitIndex, ...]
    axis_dof: int
    link_dof: int
    outgb_eq: int
    mass_diag: np.ndarray
    """(nv,) constant diagonal of M [kg m^2]."""
    eq_j1: np.ndarray
    """(neq,) DOF of each equality's first joint."""
    eq_j2: np.ndarray
    eq_c1: np.ndarray
    """(neq,) ratio of ``q1 = c0 + c1 q2``."""
    eq_names: tuple[str, ...]
    """Equality names in model order."""
    load: LoadCfg


def _work(force: np.ndarray, vbar: np.ndarray, dt: float) -> float:
    return float(np.sum(force * vbar) * dt)


def electrical_power_W(motor, current_A: np.ndarray, vbar: np.ndarray) -> np.ndarray:
    """Electrical power ``U I`` with ``U = R I + k_t v_bar`` (physics.motor_voltage) [W]."""
    return current_A * ph.motor_voltage(motor, current_A, vbar)


def compute_ledger(tr: Trace, ix: ModelIndex) -> dict:
    """Per-unit and total energies of a rollout [J] (see module docstring).

    Returns a JSON-ready dict ``{"units": [...], "totals": {...}, "residual_J",
    "throughput_J", "residual_rel"}``; ``throughput_J`` is the gross electrical energy
    ``int sum |U I| dt`` that the residual is measured against.
    """
    dt = tr.dt_s
    V = tr.qvel
    vbar = 0.5 * (V[1:] + V[:-1])
    M = ix.mass_diag
    dke = 0.5 * M * (V[-1] ** 2 - V[0] ** 2)
    # Equality forces per DOF (J^T f) and each equality's work.
    eq_rel_v = vbar[:, ix.eq_j1] - ix.eq_c1 * vbar[:, ix.eq_j2]
    eq_loss = -np.sum(tr.eq_force * eq_rel_v, axis=0) * dt
    eq_dof = np.zeros_like(tr.constraint)
    np.add.at(eq_dof.T, ix.eq_j1, tr.eq_force.T)
    np.add.at(eq_dof.T, ix.eq_j2, -(ix.eq_c1 * tr.eq_force).T)
    limit_force = tr.constraint - eq_dof - tr.friction_force
    units, tot = [], dict.fromkeys(
        ["energy_J", "energy_no_regen_J", "joule_J", "friction_J", "gearing_J", "hysteresis_J",
         "clutch_slip_J", "ratchet_J", "drivetrain_J", "spring_stored_J", "kinetic_J",
         "spring_work_J"], 0.0)  # fmt: skip
    gross = 0.0
    accounted_dofs = set()
    for u in ix.units:
        m, d = u.motor, u.motor_dof
        current = tr.actuator_force[:, u.motor_act] / m.k_t
        P = electrical_power_W(m, current, vbar[:, d])
        e = {
            "name": u.name,
            "kind": u.kind,
            "energy_J": float(np.sum(P) * dt),
            "energy_no_regen_J": float(np.sum(np.maximum(P, 0.0)) * dt),
            "joule_J": float(np.sum(ph.joule_loss_W(m, current)) * dt),
            "friction_J": float(np.sum(ph.friction_loss_W(m, vbar[:, d])) * dt),
            "gearing_J": -_work(tr.applied[:, d], vbar[:, d], dt),
            "kinetic_J": float(dke[d]),
            "hysteresis_J": 0.0,
            "clutch_slip_J": float(sum(eq_loss[i] for i in u.clutch_eqs)),
            "drivetrain_J": float(sum(eq_loss[i] for i in u.gear_eqs)),
            "ratchet_J": 0.0,
            "spring_stored_J": 0.0,
            "spring_work_J": 0.0,
        }
        accounted_dofs.add(d)
        gross += float(np.sum(np.abs(P)) * dt)
        if u.kind == "ct":
            dd, pd = u.drum_dof, u.pulley_dof
            e["hysteresis_J"] = -_work(tr.friction_force[:, dd], vbar[:, dd], dt)
            e["ratchet_J"] = -_work(limit_force[:, dd], vbar[:, dd], dt)
            q0, q1 = tr.qpos[0, dd], tr.qpos[-1, dd]
            e["spring_stored_J"] = float(
                ph.spring_stored_energy_J(u.spring, q1) - ph.spring_stored_energy_J(u.spring, q0)
            )
            e["spring_work_J"] = _work(tr.actuator_force[:, u.spring_act], vbar[:, dd], dt)
            e["kinetic_J"] += float(dke[dd] + dke[pd])
            accounted_dofs |= {dd, pd}
        e["losses_J"] = (
            e["joule_J"] + e["friction_J"] + e["gearing_J"] + e["hysteresis_J"]
            + e["clutch_slip_J"] + e["drivetrain_J"] + e["ratchet_J"]
        )  # fmt: skip
        units.append(e)
        for k in tot:
            tot[k] += e[k]
    a, lk = ix.axis_dof, ix.link_dof
    ld = ix.load
    th0, th1 = tr.qpos[0, lk], tr.qpos[-1, lk]
    tot["output_gearbox_J"] = -_work(tr.applied[:, a], vbar[:, a], dt)
    tot["link_damping_J"] = float(np.sum(ld.nu_out * vbar[:, lk] ** 2) * dt)
    tot["drivetrain_J"] += float(eq_loss[ix.outgb_eq])
    tot["kinetic_J"] += float(dke[a] + dke[lk])
    tot["potential_J"] = float(ld.MgL * (np.cos(th0) - np.cos(th1)))
    accounted_dofs |= {a, lk}
    tot["unaccounted_kinetic_J"] = float(
        sum(dke[i] for i in range(len(dke)) if i not in accounted_dofs)
    )
    tot["losses_J"] = (
        tot["joule_J"] + tot["friction_J"] + tot["gearing_J"] + tot["output_gearbox_J"]
        + tot["link_damping_J"] + tot["hysteresis_J"] + tot["clutch_slip_J"]
        + tot["drivetrain_J"] + tot["ratchet_J"]
    )  # fmt: skip
    stored = tot["kinetic_J"] + tot["potential_J"] + tot["spring_stored_J"]
    stored += tot["unaccounted_kinetic_J"]
    tot["stored_change_J"] = stored
    residual = tot["energy_J"] - tot["losses_J"] - stored
    return {
        "units": units,
        "totals": tot,
        "residual_J": float(residual),
        "throughput_J": float(gross),
        "residual_rel": float(abs(residual) / gross) if gross > 0 else 0.0,
    }


def unit_series(tr: Trace, ix: ModelIndex) -> dict[str, np.ndarray]:
    """Per-unit electrical time series at the ``N + 1`` instants, ``(N + 1, n_units)``.

    The value at instant ``k >= 1`` is that of the step ending there (the current is held
    over a step); instant 0 repeats step 0. Keys: ``current_A``, ``voltage_V``, ``power_W``,
    ``motor_torque_N_m``, ``motor_speed_rad_s``, ``energy_J`` (cumulative electrical).
    """
    n = tr.qpos.shape[0]
    vbar = 0.5 * (tr.qvel[1:] + tr.qvel[:-1])
    out = {k: np.zeros((n, len(ix.units))) for k in
           ("current_A", "voltage_V", "power_W", "motor_torque_N_m", "motor_speed_rad_s",
            "energy_J")}  # fmt: skip
    for i, u in enumerate(ix.units):
        I = tr.actuator_force[:, u.motor_act] / u.motor.k_t
        U = ph.motor_voltage(u.motor, I, vbar[:, u.motor_dof])
        for key, val in (("current_A", I), ("voltage_V", U), ("power_W", U * I)):
            out[key][1:, i] = val
            out[key][0, i] = val[0] if len(val) else 0.0
        out["motor_torque_N_m"][:, i] = u.motor.k_t * out["current_A"][:, i]
        out["motor_speed_rad_s"][:, i] = tr.qvel[:, u.motor_dof]
        out["energy_J"][1:, i] = np.cumsum(U * I) * tr.dt_s
    return out


def equality_history(
    segments: list[tuple[int, np.ndarray, np.ndarray]], n: int, neq: int
) -> tuple[np.ndarray, np.ndarray]:
    """eq_active ``(n, neq)`` and offsets ``c0`` ``(n, neq)`` at each of ``n`` instants.

    ``segments`` holds ``(first instant, active equality ids, offsets)`` per lock switch.
    """
    active = np.zeros((n, neq), dtype=np.uint8)
    c0 = np.zeros((n, neq))
    bounds = [s[0] for s in segments] + [n]
    for (k0, act, off), k1 in zip(segments, bounds[1:], strict=True):
        k1 = min(k1, n)
        active[k0:k1, act] = 1
        c0[k0:k1] = off
    return active, c0


def steady_slip(
    qpos: np.ndarray, ix: ModelIndex, active: np.ndarray, c0: np.ndarray, settle: int
) -> dict[str, float]:
    """Largest ``|q1 - c0 - c1 q2|`` of each clutch (psi, gamma) while engaged, leaving out
    the first ``settle`` instants after each engagement [rad]."""
    out = {}
    for e, name in enumerate(ix.eq_names):
        if not (name.endswith("/psi") or name.endswith("/gamma")):
            continue
        on = active[:, e].astype(bool)
        ok = on.copy()
        for s in np.flatnonzero(on & ~np.r_[False, on[:-1]]):
            ok[s : s + settle] = False
        if not ok.any():
            continue
        err = np.abs(qpos[:, ix.eq_j1[e]] - c0[:, e] - ix.eq_c1[e] * qpos[:, ix.eq_j2[e]])
        out[name] = float(np.max(err[ok]))
    return out
