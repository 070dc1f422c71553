"""Hand-made SPECTA solutions for the co-simulation tests (no OCP needed).

A schedule per CT unit (``C`` charging, ``D`` connected, ``L`` locked, one letter per
segment); the spring wind follows the lock state (spec section 1); in ``C`` segments the
motor moves the spring along a quintic from the segment's start wind to a target (the wind
the next ``D`` stretch needs so the unit ends where it started). Currents come from inverse
dynamics with :mod:`specta_mj.physics`, held per interval like the solution format.
"""

from __future__ import annotations

import numpy as np

from specta_mj import catalog
from specta_mj import physics as ph
from specta_mj.design import SpectaDesign
from specta_mj.energy import UnitEnergy
from specta_mj.solution import Solution, UnitSolution
from specta_mj.task import TaskCfg, _s5


def _mid(x):
    return 0.5 * (x[1:] + x[:-1])


def _energy(name, m, J, I, w, a, T_out, w_out, eta, h) -> dict:
    wb = _mid(w)
    P = ph.motor_voltage(m, I, wb) * I
    return UnitEnergy(
        name=name,
        energy_J=float(np.sum(P * h)),
        energy_no_regen_J=float(np.sum(np.maximum(P, 0) * h)),
        joule_J=float(np.sum(ph.joule_loss_W(m, I) * h)),
        friction_J=float(np.sum(ph.friction_loss_W(m, wb) * h)),
        gearing_J=float(np.sum(ph.gearing_loss_W(T_out, w_out, eta) * h)),
        kinetic_J=float(np.sum(J * a * wb * h)),
        delivered_J=float(np.sum(T_out * w_out * h)),
    ).as_dict()


def hand_solution(
    schedules: dict[str, str],
    design: SpectaDesign = catalog.REFERENCE_SPECTA,
    task: TaskCfg | None = None,
    n1: int = 251,
    wind0_rad: float = 30.0,
) -> Solution:
    """A consistent Solution for the given schedules (missing units stay locked)."""
    task = task or TaskCfg()
    n2 = len(next(iter(schedules.values())))
    t = task.grid(n1)
    h = np.diff(t)
    prof = task.profile(t)
    og = design.output_gearbox
    edges = np.linspace(0.0, task.duration, n2 + 1)
    seg = np.minimum((t / task.duration * n2).astype(int), n2 - 1)
    seg_int = np.minimum(((t[:-1] + t[1:]) / 2 / task.duration * n2).astype(int), n2 - 1)
    units, T_springs_axis = [], np.zeros(n1 - 1)
    for u in design.ct_units:
        sched = schedules.get(u.name, "L" * n2)
        wind = np.full(n1, wind0_rad)
        # Wind: D follows the output; C moves to what the remaining D stretches need.
        cur = wind0_rad
        for s in range(n2):
            k = np.flatnonzero(seg == s)
            k0 = k[0] - 1 if k[0] > 0 else 0
            if sched[s] == "D":
                wind[k] = cur - og.n * (prof.theta[k] - prof.theta[k0])
            elif sched[s] == "C":
                rest = [i for i in range(s + 1, n2) if sched[i] == "D"]
                if rest:
                    # Wind needed so that the next D stretch ends at wind0 when all D
                    # stretches are consecutive (the schedules used in tests are).
                    kk = np.flatnonzero(np.isin(seg, rest))
                    target = wind0_rad + og.n * (prof.theta[kk[-1]] - prof.theta[kk[0] - 1])
                else:
                    target = wind0_rad
                x = (t[k] - t[k0]) / (t[k[-1]] - t[k0])
                wind[k] = cur + (target - cur) * _s5(x)[0]
            else:
                wind[k] = cur
            cur = wind[k[-1]]
        n = u.gearbox.n
        m = u.motor
        w_drum = np.gradient(wind, t)
        # Motor follows the drum only while charging; at rest otherwise.
        charging_node = np.array([sched[s] == "C" for s in seg])
        w_drum_c = np.where(charging_node, w_drum, 0.0)
        # exact speeds of the quintic where charging
        w_m = n * w_drum_c
        theta_m = np.concatenate([[0.0], np.cumsum(h * _mid(w_m))])
        a_m = np.diff(w_m) / h
        lam_int = np.array([sched[s] for s in seg_int])
        T_s = ph.spring_torque(u.spring, _mid(wind), 0.0, rising_region=False)
        T_c = np.where(lam_int == "C", T_s, 0.0)
        w_drum_bar = _mid(w_m) / n
        T_in = ph.gearbox_input_torque(T_c, w_drum_bar, n, u.gearbox.eta)
        I = ph.motor_current(m, u.J_motor_side, a_m, _mid(w_m), T_in)
        U = ph.motor_voltage(m, I, _mid(w_m))
        T_springs_axis += np.where(lam_int == "D", T_s, 0.0)
        units.append(
            UnitSolution(
                name=u.name,
                kind="ct",
                current_A=I,
                voltage_V=U,
                motor_speed_rad_s=w_m,
                motor_angle_rad=theta_m,
                torque_N_m=T_c,
                energy=_energy(
                    u.name, m, u.J_motor_side, I, w_m, a_m, T_c, w_drum_bar, u.gearbox.eta, h
                ),
                schedule=sched,
                spring_wind_rad=wind,
            )  # fmt: skip
        )
    c = design.continuous
    m, gb = c.motor, c.gearbox
    T_link_bar, om_bar = _mid(prof.torque), _mid(prof.omega)
    T_ax = ph.gearbox_input_torque(T_link_bar, om_bar, og.n, og.eta)
    T_q = T_ax - T_springs_axis
    w_ax = og.n * prof.omega
    w_m = gb.n * w_ax
    a_m = np.diff(w_m) / h
    T_in = ph.gearbox_input_torque(T_q, _mid(w_ax), gb.n, gb.eta)
    I = ph.motor_current(m, c.J_motor_side, a_m, _mid(w_m), T_in)
    U = ph.motor_voltage(m, I, _mid(w_m))
    e_q = _energy(c.name, m, c.J_motor_side, I, w_m, a_m, T_q, _mid(w_ax), gb.eta, h)
    units.append(
        UnitSolution(
            name=c.name,
            kind="continuous",
            current_A=I,
            voltage_V=U,
            motor_speed_rad_s=w_m,
            motor_angle_rad=gb.n * og.n * prof.theta,
            torque_N_m=T_q,
            energy=e_q,
        )  # fmt: skip
    )
    total = sum(u.energy["energy_J"] for u in units)
    return Solution(
        status="optimal",
        message="hand-made test solution",
        design=design,
        task=task,
        options={"N1": n1, "N2": n2, "hysteresis": 0.0, "rising_region": False},
        t=t,
        segment_edges_s=edges,
        link={
            "theta_rad": prof.theta,
            "omega_rad_s": prof.omega,
            "alpha_rad_s2": prof.alpha,
            "torque_N_m": prof.torque,
        },  # fmt: skip
        units=units,
        output_gearbox={"gearing_J": 0.0, "axis_torque_N_m": T_ax},
        totals={"energy_J": total},
        stiff={},
    )


def test_hand_solution_winds_back_to_start():
    sol = hand_solution({"unit1": "CDDDDDDC"})
    w = sol.unit("unit1").spring_wind_rad
    assert abs(w[-1] - w[0]) < 1e-6
    assert np.all(w >= 0)
