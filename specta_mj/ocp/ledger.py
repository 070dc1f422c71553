"""Turn an NLP solution vector into a :class:`~specta_mj.solution.Solution`'s trajectories
and loss ledger, with the same interval equations that built the NLP (numpy this time)."""

from __future__ import annotations

import numpy as np

from specta_mj.energy import UnitEnergy
from specta_mj.ocp.discretization import continuous_intervals, mean, unit_intervals
from specta_mj.ocp.nlp import ScheduleNLP
from specta_mj.solution import UnitSolution
from specta_mj.task import TaskProfile


def _energy(name: str, h: float, q: dict) -> dict:
    return UnitEnergy(
        name=name,
        energy_J=float(h * np.sum(q["power_W"])),
        energy_no_regen_J=float(h * np.sum(np.maximum(q["power_W"], 0.0))),
        joule_J=float(np.sum(q["joule_J"])),
        friction_J=float(np.sum(q["friction_J"])),
        gearing_J=float(np.sum(q["gearing_J"])),
        kinetic_J=float(np.sum(q["kinetic_J"])),
        delivered_J=float(np.sum(q["delivered_J"])),
    ).as_dict()


def _angle(h: float, w: np.ndarray) -> np.ndarray:
    return np.concatenate([[0.0], np.cumsum(h * mean(w))])


def evaluate(
    nlp: ScheduleNLP,
    x: np.ndarray,
    params: np.ndarray,
    profile: TaskProfile,
    schedules: list[str],
) -> tuple[list[UnitSolution], dict, dict]:
    """Trajectories and ledger of a joint-NLP solution.

    Returns:
        ``(units, output_gearbox, totals)`` as stored in a Solution.
    """
    design, opt = nlp.design, nlp.options
    N = opt.N1
    h, w_axis, T_axis = float(params[0]), params[1 : 1 + N], params[1 + N :]
    w_axis_bar, T_axis_bar = mean(w_axis), mean(T_axis)
    parts = nlp.split(x)
    units, T_conn = [], 0.0
    totals = dict.fromkeys(
        ("energy_J", "energy_no_regen_J", "joule_J", "friction_J", "gearing_J",
         "hysteresis_J", "spring_stored_J", "kinetic_J"), 0.0,
    )  # fmt: skip
    for i, u in enumerate(design.ct_units):
        cC = nlp.M @ parts[f"cC{i}"]
        cD = nlp.M @ parts[f"cD{i}"]
        w, th, I = parts[f"w{i}"], parts[f"th{i}"], parts[f"I{i}"]
        q = unit_intervals(
            u, nlp.springs[i], h, w_axis_bar, w, th, I, cC, cD,
            opt.eps_power_W, opt.eps_rate_rad_s,
        )  # fmt: skip
        T_conn = T_conn + cD * q["T"]
        e = _energy(u.name, h, q)
        totals["hysteresis_J"] += float(np.sum(q["hysteresis_J"]))
        totals["spring_stored_J"] += float(np.sum(q["stored_J"]))
        units.append(
            UnitSolution(
                name=u.name,
                kind="ct",
                schedule=schedules[i],
                current_A=I,
                voltage_V=u.motor.R * I + u.motor.k_t * mean(w),
                motor_speed_rad_s=w,
                motor_angle_rad=_angle(h, w),
                torque_N_m=q["T"],
                spring_wind_rad=th,
                energy=e,
            )
        )
    cq = design.continuous
    T_q = T_axis_bar - T_conn
    qc = continuous_intervals(cq, h, w_axis, T_q, None, opt.eps_power_W)
    w_q = cq.gearbox.n * w_axis
    units.append(
        UnitSolution(
            name=cq.name,
            kind="continuous",
            current_A=qc["I"],
            voltage_V=cq.motor.R * qc["I"] + cq.motor.k_t * mean(w_q),
            motor_speed_rad_s=w_q,
            motor_angle_rad=cq.gearbox.n * design.output_gearbox.n * profile.theta,
            torque_N_m=T_q,
            energy=_energy(cq.name, h, qc),
        )
    )
    for un in units:
        for k in ("energy_J", "energy_no_regen_J", "joule_J", "friction_J", "gearing_J",
                  "kinetic_J"):  # fmt: skip
            totals[k] += un.energy[k]
    axis_work = h * np.sum(T_axis_bar * w_axis_bar)
    link_work = h * np.sum(mean(profile.torque) * mean(profile.omega))
    og = float(axis_work - link_work)
    totals["output_gearbox_J"] = og
    totals["link_work_J"] = float(link_work)
    dissipated = (
        totals["joule_J"] + totals["friction_J"] + totals["gearing_J"] + og + totals["hysteresis_J"]
    )
    totals["balance_residual_J"] = float(
        totals["energy_J"]
        - dissipated
        - totals["kinetic_J"]
        - totals["spring_stored_J"]
        - totals["link_work_J"]
    )
    return units, {"gearing_J": og, "axis_torque_N_m": T_axis_bar}, totals
