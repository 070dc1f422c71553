"""A physically consistent Solution built without the OCP, for the table, JSON and plot tests.

The schedule is fixed: the first CT unit is connected (``D``) for the whole task, every other
CT unit locked (``L``), and the continuous unit supplies the rest of the axis torque by
inverse dynamics, with the same physics functions as the stiff baseline. The spring returns to
its start wind angle because the link does, so nothing is borrowed from it.
"""

from __future__ import annotations

import numpy as np

from specta_mj import catalog
from specta_mj import physics as ph
from specta_mj.design import SpectaDesign, StiffDesign
from specta_mj.energy import UnitEnergy
from specta_mj.solution import Solution, UnitSolution
from specta_mj.stiff import stiff_baseline
from specta_mj.task import TaskCfg


def _mid(x: np.ndarray) -> np.ndarray:
    return 0.5 * (x[1:] + x[:-1])


def _idle_ct(
    name: str, n1: int, n2: int, wind_rad: np.ndarray, letter: str, T_spring: float
) -> UnitSolution:
    zeros = np.zeros(n1)
    held = np.zeros(n1 - 1)
    energy = UnitEnergy(
        name=name, energy_J=0.0, energy_no_regen_J=0.0, joule_J=0.0, friction_J=0.0,
        gearing_J=0.0, kinetic_J=0.0, delivered_J=0.0,
    )  # fmt: skip
    return UnitSolution(
        name=name, kind="ct", current_A=held, voltage_V=held, motor_speed_rad_s=zeros,
        motor_angle_rad=zeros, torque_N_m=np.full(n1 - 1, T_spring), energy=energy.as_dict(),
        schedule=letter * n2, spring_wind_rad=wind_rad,
    )  # fmt: skip


def fixture_solution(
    design: SpectaDesign = catalog.REFERENCE_SPECTA,
    task: TaskCfg | None = None,
    n1: int = 251,
    n2: int = 8,
    wind0_rad: float = 30.0,
    stiff: StiffDesign | None = None,
) -> Solution:
    """Solution with CT unit 1 connected throughout, the other CT units locked."""
    task = task or TaskCfg()
    t = task.grid(n1)
    prof = task.profile(t)
    og = design.output_gearbox
    w_ax = og.n * prof.omega
    # Interval rule of the solution format: means of the two nodes.
    T_link_bar, omega_bar = _mid(prof.torque), _mid(prof.omega)
    T_ax_bar = ph.gearbox_input_torque(T_link_bar, omega_bar, og.n, og.eta)

    ct = design.ct_units
    units = []
    T_spring = 0.0
    for i, u in enumerate(ct):
        if i == 0:
            T_spring = ph.spring_torque(u.spring, wind0_rad, 0.0, rising_region=False)
            wind = wind0_rad - og.n * prof.theta
            units.append(_idle_ct(u.name, n1, n2, wind, "D", T_spring))
        else:
            wind = np.full(n1, u.spring.rising_rad)
            units.append(_idle_ct(u.name, n1, n2, wind, "L", u.spring.T_spring))

    # Continuous unit, per interval as the solution format holds it: current constant over
    # the interval (zero-order hold), speeds at the interval mean, acceleration constant.
    c = design.continuous
    m, gb = c.motor, c.gearbox
    h = np.diff(t)
    w_m = gb.n * w_ax
    a_m, w_m_bar, w_ax_bar = np.diff(w_m) / h, _mid(w_m), _mid(w_ax)
    T_q = T_ax_bar - T_spring
    T_in = ph.gearbox_input_torque(T_q, w_ax_bar, gb.n, gb.eta)
    I = ph.motor_current(m, c.J_motor_side, a_m, w_m_bar, T_in)
    U = ph.motor_voltage(m, I, w_m_bar)
    P = U * I
    e_q = UnitEnergy(
        name=c.name,
        energy_J=float(np.sum(P * h)),
        energy_no_regen_J=float(np.sum(np.maximum(P, 0.0) * h)),
        joule_J=float(np.sum(ph.joule_loss_W(m, I) * h)),
        friction_J=float(np.sum(ph.friction_loss_W(m, w_m_bar) * h)),
        gearing_J=float(np.sum(ph.gearing_loss_W(T_q, w_ax_bar, gb.eta) * h)),
        kinetic_J=float(np.sum(c.J_motor_side * a_m * w_m_bar * h)),
        delivered_J=float(np.sum(T_q * w_ax_bar * h)),
    )
    units.append(
        UnitSolution(
            name=c.name,
            kind="continuous",
            current_A=I,
            voltage_V=U,
            motor_speed_rad_s=w_m,
            motor_angle_rad=gb.n * og.n * prof.theta,
            torque_N_m=T_q,
            energy=e_q.as_dict(),
        )  # fmt: skip
    )
    # Output gearbox and link; the axis torque is the continuous unit's plus the spring's.
    out_J = float(np.sum(ph.gearing_loss_W(T_link_bar, omega_bar, og.eta) * h))
    link_J = float(np.sum(T_link_bar * omega_bar * h))
    # The stored energy changes by minus the work the spring gives the axis.
    stored_J = -float(np.sum(T_spring * w_ax_bar * h))
    joule = sum(x.energy["joule_J"] for x in units)
    friction = sum(x.energy["friction_J"] for x in units)
    gearing = sum(x.energy["gearing_J"] for x in units)
    kinetic = sum(x.energy["kinetic_J"] for x in units)
    energy = sum(x.energy["energy_J"] for x in units)
    residual = energy - (joule + friction + gearing + out_J + kinetic + link_J + stored_J)
    totals = {
        "energy_J": energy,
        "energy_no_regen_J": sum(x.energy["energy_no_regen_J"] for x in units),
        "joule_J": joule,
        "friction_J": friction,
        "gearing_J": gearing,
        "output_gearbox_J": out_J,
        "hysteresis_J": 0.0,
        "spring_stored_J": stored_J,
        "kinetic_J": kinetic,
        "link_work_J": link_J,
        "balance_residual_J": residual,
    }
    stiff_res = stiff_baseline(stiff or catalog.STIFF_REFERENCE, prof)
    stiff_dict = {**stiff_res.energy.as_dict(), "violations": list(stiff_res.violations)}
    return Solution(
        status="optimal",
        message="fixture: unit 1 connected, other CT units locked",
        design=design,
        task=task,
        options={"N1": n1, "N2": n2, "hysteresis": 0.0, "rising_region": False, "method": "bnb"},
        t=t,
        segment_edges_s=np.linspace(0.0, task.duration, n2 + 1),
        link={
            "theta_rad": prof.theta,
            "omega_rad_s": prof.omega,
            "alpha_rad_s2": prof.alpha,
            "torque_N_m": prof.torque,
        },
        units=units,
        output_gearbox={"gearing_J": out_J, "axis_torque_N_m": T_ax_bar},
        totals=totals,
        stiff=stiff_dict,
        solve_time_s=0.0,
        nlp_count=0,
    )
