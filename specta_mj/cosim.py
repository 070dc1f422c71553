"""The co-simulation loop: replay a solution on the MuJoCo model, headless, at 1 ms.

Per step the Python work is kept to what MuJoCo cannot do natively:

1. at lock-switch steps, :class:`~specta_mj.locks.LockSwitch` changes ``eq_active``,
   resets offsets and moves ratchet limits;
2. the controller's precomputed command row goes into ``data.ctrl`` (each motor driver is
   a native affine actuator: ``k_t I_ff + kp (theta_ref - theta) + kv (w_ref - w)``);
3. gearbox efficiency: from the torque the gearbox transmitted in the previous step
   (the equality force on the motor side), the extra torque ``-(T/n) (1/C - 1)`` with
   ``C`` of :func:`specta_mj.physics.efficiency_factor` (one step of lag);
4. ``mj_step`` and a few row copies into the trace.

Every ``voltage_refresh_steps`` the current limit of each driver is narrowed to what the
supply voltage allows at the present speed; every ``check_every_steps`` the state is checked
for NaN and constraint violation (divergence stops the run, keeping the log).
The ledger (:mod:`specta_mj.ledger`) is computed afterwards from the trace.
"""

from __future__ import annotations

import json
import time
from dataclasses import asdict, dataclass, field

import mujoco
import numpy as np

from controllers import ControlContext, Controller, OcpTracking
from specta_mj import names
from specta_mj import physics as ph
from specta_mj import validate as v
from specta_mj.design import SpectaDesign
from specta_mj.exceptions import ConfigError, SolutionFormatError
from specta_mj.ledger import (
    ModelIndex,
    Trace,
    UnitIndex,
    compute_ledger,
    equality_history,
    steady_slip,
    unit_series,
)
from specta_mj.locks import LockSwitch, reset_all_offsets
from specta_mj.mjcf import (
    FINGERPRINT_TEXT,
    LOAD_TEXT,
    ModelCfg,
    build_model,
    check_names,
    element_id,
    joint_dof,
    model_text,
)
from specta_mj.rollout_log import RolloutLog
from specta_mj.solution import Solution, task_to_dict


@dataclass(frozen=True, kw_only=True)
class CosimCfg:
    """How a rollout runs."""

    model: ModelCfg = field(default_factory=ModelCfg)
    """Modelling assumptions of the MuJoCo model."""
    hysteresis: float | None = None
    """Spring hysteresis fraction in the run; None: the solution's option (its springs'
    data value when that is None too)."""
    log_stride: int = 10
    """Log every n-th step in the rollout log (the ledger always uses every step)."""
    voltage_refresh_steps: int = 10
    """Steps between updates of the voltage-dependent current limits (and ratchets)."""
    voltage_margin_V: float = 6.0
    """Within this of U_max (back-EMF + R I_nom), the current limit follows every step."""
    check_every_steps: int = 100
    """Steps between divergence checks."""
    diverge_slip_rad: float = 1e-2
    """A rigid equality violated beyond this stops the run as diverged [rad]."""
    settle_s: float = 0.05
    """Time after an engagement excluded from the steady-slip figure [s]."""
    suppress: tuple[str, ...] = ()
    """Clutch equalities whose engagement fails (fault injection, e.g. ``unit1/gamma``)."""

    def __post_init__(self) -> None:
        for f in ("log_stride", "voltage_refresh_steps", "check_every_steps"):
            val = getattr(self, f)
            if not isinstance(val, int) or val < 1:
                raise ConfigError(f, val, "an integer >= 1")
        if self.hysteresis is not None:
            v.in_range("hysteresis", self.hysteresis, 0.0, 0.99)
        v.positive("diverge_slip_rad", self.diverge_slip_rad)
        v.non_negative("voltage_margin_V", self.voltage_margin_V)
        v.non_negative("settle_s", self.settle_s)


@dataclass
class RolloutResult:
    """A finished (or diverged) rollout."""

    log: RolloutLog
    ledger: dict
    summary: dict
    status: str
    """``"completed"`` or ``"diverged"``."""
    message: str
    trace: Trace | None = None

    @property
    def ok(self) -> bool:
        """True when the rollout completed."""
        return self.status == "completed"


def _check_solution(sol: Solution, model: mujoco.MjModel | None) -> SpectaDesign:
    design = sol.design
    if not isinstance(design, SpectaDesign):
        raise SolutionFormatError(f"solution design {design.name!r} is not a SPECTA design")
    if not sol.ok:
        raise SolutionFormatError(f"solution status is {sol.status!r} ({sol.message}); only "
                                  "an optimal solution can be rolled out")  # fmt: skip
    n_seg = len(sol.segment_edges_s) - 1
    n1 = len(sol.t)
    for cfg_u in (*design.ct_units, design.continuous):
        try:
            u = sol.unit(cfg_u.name)
        except KeyError:
            raise SolutionFormatError(f"the solution has no unit {cfg_u.name!r}") from None
        sizes = {
            "current_A": (u.current_A, n1 - 1),
            "motor_speed_rad_s": (u.motor_speed_rad_s, n1),
            "motor_angle_rad": (u.motor_angle_rad, n1),
        }
        if cfg_u in design.ct_units:
            sizes["spring_wind_rad"] = (u.spring_wind_rad, n1)
            if len(u.schedule) != n_seg:
                raise SolutionFormatError(
                    f"{u.name}: schedule {u.schedule!r} has "
                    f"{len(u.schedule)} letters for {n_seg} segments"
                )
        for key, (arr, size) in sizes.items():
            if arr is None or len(arr) != size:
                got = None if arr is None else len(arr)
                raise SolutionFormatError(f"{u.name}.{key} has {got} values, expected {size}")
    if model is not None:
        fp = model_text(model, FINGERPRINT_TEXT)
        if fp != design.fingerprint():
            raise SolutionFormatError(
                f"the solution is for design {design.name!r} (fingerprint "
                f"{design.fingerprint()}), the model was built for fingerprint {fp!r}"
            )
        text = model_text(model, LOAD_TEXT)
        want = asdict(sol.task.load)
        have = json.loads(text) if text else None
        if have != want:
            raise SolutionFormatError(
                f"the solution's load {want} differs from the model's load {have}"
            )
    return design


def model_index(model, design: SpectaDesign, load) -> ModelIndex:
    """Where every unit, DOF and equality of ``design`` lives in ``model`` (for the ledger)."""
    A = mujoco.mjtObj.mjOBJ_ACTUATOR
    E = mujoco.mjtObj.mjOBJ_EQUALITY
    units = []
    for u in design.ct_units:
        units.append(
            UnitIndex(
                name=u.name, kind="ct", motor=u.motor,
                motor_dof=joint_dof(model, names.motor(u.name)),
                motor_act=element_id(model, A, names.motor(u.name)),
                drum_dof=joint_dof(model, names.drum(u.name)),
                pulley_dof=joint_dof(model, names.pulley(u.name)),
                spring_act=element_id(model, A, names.spring(u.name)),
                spring=u.spring,
                clutch_eqs=(element_id(model, E, names.psi(u.name)),
                            element_id(model, E, names.gamma(u.name))),
                gear_eqs=(element_id(model, E, names.belt(u.name)),),
            )
        )  # fmt: skip
    c = design.continuous
    units.append(
        UnitIndex(
            name=c.name, kind="continuous", motor=c.motor,
            motor_dof=joint_dof(model, names.motor(c.name)),
            motor_act=element_id(model, A, names.motor(c.name)),
            gear_eqs=(element_id(model, E, names.gear(c.name)),),
        )
    )  # fmt: skip
    d = mujoco.MjData(model)
    mujoco.mj_forward(model, d)
    M = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, d, M)
    dof = model.jnt_dofadr
    return ModelIndex(
        units=tuple(units),
        axis_dof=joint_dof(model, names.OUTPUT_AXIS),
        link_dof=joint_dof(model, names.LINK),
        outgb_eq=element_id(model, E, names.OUTPUT_GEARBOX),
        mass_diag=np.diag(M).copy(),
        eq_j1=np.array([dof[j] for j in model.eq_obj1id], dtype=int),
        eq_j2=np.array([dof[j] for j in model.eq_obj2id], dtype=int),
        eq_c1=model.eq_data[:, 1].copy(),
        eq_names=tuple(model.equality(e).name for e in range(model.neq)),
        load=load,
    )


def gearbox_terms(
    design: SpectaDesign, ix: ModelIndex
) -> list[tuple[int, int, float, float, float]]:
    """(source dof, apply dof, c, k_fwd, k_back) per lossy gearbox.

    Transmitted torque referred to the input side ``T_in = c * qfrc_constraint[source]``;
    the extra input torque is ``T_in * k`` with ``k = 1 - 1/C`` for forward power
    (``T_in w_in >= 0``) and backward power. ``C`` comes from physics.efficiency_factor.
    """
    out = []

    def ks(eta: float) -> tuple[float, float]:
        c_fwd = float(ph.efficiency_factor(1.0, eta))
        c_back = float(ph.efficiency_factor(-1.0, eta))
        return 1.0 - 1.0 / c_fwd, 1.0 - 1.0 / c_back

    for u, cfg in zip(ix.units, [*design.ct_units, design.continuous], strict=True):
        if cfg.gearbox.eta < 1.0:
            out.append((u.motor_dof, u.motor_dof, -1.0, *ks(cfg.gearbox.eta)))
    og = design.output_gearbox
    if og.eta < 1.0:
        out.append((ix.link_dof, ix.axis_dof, 1.0 / og.n, *ks(og.eta)))
    return out


def _initial_state(model, data, sol: Solution, design: SpectaDesign) -> None:
    og = design.output_gearbox.n
    prof0 = sol.task.profile(np.array([0.0]))
    th0, w0 = float(prof0.theta[0]), float(prof0.omega[0])
    q = {names.LINK: th0, names.OUTPUT_AXIS: og * th0}
    w = {names.LINK: w0, names.OUTPUT_AXIS: og * w0}
    for u in design.ct_units:
        us = sol.unit(u.name)
        q[names.motor(u.name)] = float(us.motor_angle_rad[0])
        w[names.motor(u.name)] = float(us.motor_speed_rad_s[0])
        q[names.drum(u.name)] = float(us.spring_wind_rad[0])
        q[names.pulley(u.name)] = og * th0
        w[names.pulley(u.name)] = og * w0
    c = design.continuous
    q[names.motor(c.name)] = float(sol.unit(c.name).motor_angle_rad[0])
    w[names.motor(c.name)] = float(sol.unit(c.name).motor_speed_rad_s[0])
    for n, val in q.items():
        data.qpos[model.jnt_qposadr[element_id(model, mujoco.mjtObj.mjOBJ_JOINT, n)]] = val
    for n, val in w.items():
        data.qvel[joint_dof(model, n)] = val
    reset_all_offsets(model, data)


def rollout(
    sol: Solution,
    *,
    controller: Controller | None = None,
    cfg: CosimCfg | None = None,
    model: mujoco.MjModel | None = None,
    keep_trace: bool = False,
) -> RolloutResult:
    """Replay ``sol`` on the MuJoCo model of its design; return log, ledger and summary.

    Args:
        sol: An optimal solution (``specta solve --out``).
        controller: Control law; default :class:`controllers.OcpTracking`.
        cfg: Run options; default :class:`CosimCfg`.
        model: A compiled model (e.g. from an MJCF file); default built from the
            solution's design and load. Its design fingerprint must match the solution's.
        keep_trace: Also return the full-resolution per-step trace.

    Raises:
        SolutionFormatError: not optimal, schedule length mismatch, another design.
        ConfigError: a model lacking a named element; LockStateError: a forbidden state.
    """
    cfg = cfg or CosimCfg()
    controller = controller or OcpTracking()
    design = _check_solution(sol, model)
    load = sol.task.load
    if model is None:
        model = build_model(design, load, cfg.model)
    else:
        check_names(model, design, "model")
        model = _copy_model(model)
    dt = float(model.opt.timestep)
    n_steps = int(round(sol.task.duration / dt))
    t_steps = np.arange(n_steps) * dt
    plan = controller.plan(ControlContext(sol, t_steps, cfg.model))
    data = mujoco.MjData(model)
    ix = model_index(model, design, load)
    locks = LockSwitch(model, data, design, cfg.suppress)

    # The solution's assumption (SolveOptions: 0.0 ideal springs; None: each spring's data).
    hyst = cfg.hysteresis if cfg.hysteresis is not None else sol.options.get("hysteresis", 0.0)
    for u, ui in zip(design.ct_units, ix.units, strict=False):
        h = u.spring.hysteresis if hyst is None else hyst
        model.dof_frictionloss[ui.drum_dof] = h * u.spring.T_spring
    fric_dofs = np.flatnonzero(model.dof_frictionloss > 0)

    ctrl_tab = _command_table(model, ix, plan, n_steps)
    vlim = VoltageLimit(model, ix, cfg.voltage_margin_V)
    motor_dofs = vlim.motor_dofs

    _initial_state(model, data, sol, design)
    switch_steps = np.round(np.asarray(plan.switch_times_s) / dt).astype(int)
    gbs = gearbox_terms(design, ix)

    nq, nv, nu, neq = model.nq, model.nv, model.nu, model.neq
    Q = np.zeros((n_steps + 1, nq))
    V = np.zeros((n_steps + 1, nv))
    F = np.zeros((n_steps, nu))
    CON = np.zeros((n_steps, nv))
    EFC = np.zeros((n_steps, neq + len(fric_dofs)))
    seg_rows: list[tuple[int, np.ndarray, np.ndarray]] = []  # (first step, active eqs, c0)
    lock_hist: list[tuple[int, np.ndarray]] = []
    switches = 0

    def apply_switch(k: int, modes: dict) -> int:
        before = locks.lock_array().copy()
        locks.apply_all(modes)
        after = locks.lock_array()
        active = np.flatnonzero(data.eq_active).astype(int)
        seg_rows.append((k, active, model.eq_data[:, 0].copy()))
        lock_hist.append((k, after.copy()))
        changed = np.any(before != after, axis=1) & np.all(before >= 0, axis=1)
        return int(np.sum(changed))

    qfc, qv, qa, ctrl = data.qfrc_constraint, data.qvel, data.qfrc_applied, data.ctrl
    af = data.actuator_force
    Q[0], V[0] = data.qpos, data.qvel
    next_sw = 0
    if len(switch_steps) == 0 or switch_steps[0] != 0:
        raise ConfigError("switch_times_s[0]", plan.switch_times_s[:1], "0 (the initial state)")
    missing = [u.name for u in design.ct_units if u.name not in plan.switch_modes[0]]
    if missing:
        raise ConfigError("switch_modes[0]", sorted(plan.switch_modes[0]),
                          f"a mode for every CT unit (missing {missing})")  # fmt: skip
    sw_steps = [int(s) for s in switch_steps] + [-1]
    status, message, k_end = "completed", "", n_steps
    wall0, cpu0 = time.perf_counter(), time.process_time()
    step = mujoco.mj_step
    refresh, check = cfg.voltage_refresh_steps, cfg.check_every_steps
    near = False
    n_rows = 0
    mujoco.mj_forward(model, data)
    con_init = data.qfrc_constraint.copy()
    verify = False
    # Stretches between events (voltage refresh, lock switch, end): the inner loop does
    # only the per-step work.
    marks = set(range(0, n_steps, refresh)) | {s for s in sw_steps if 0 <= s < n_steps}
    bounds = sorted(marks | {n_steps})
    for a, b in zip(bounds[:-1], bounds[1:], strict=True):
        if a == sw_steps[next_sw]:
            while sw_steps[next_sw] == a:
                switches += apply_switch(a, plan.switch_modes[next_sw])
                next_sw += 1
            n_rows = len(seg_rows[-1][1]) + len(fric_dofs)
            verify = True
        if a % refresh == 0:
            locks.advance_ratchets()
            w = qv[motor_dofs]
            near = vlim.near(w)
            vlim(w)
        for k in range(a, b):
            if near:  # close to the voltage limit: its current bound follows every step
                vlim(qv[motor_dofs])
            ctrl[:] = ctrl_tab[k]
            for src, app, c, kf, kb in gbs:
                T = c * qfc.item(src)  # .item(): a Python float, cheaper than a numpy scalar
                qa[app] = T * (kf if T * qv.item(app) >= 0.0 else kb)
            step(model, data)
            V[k + 1] = qv
            F[k] = af
            CON[k] = qfc
            EFC[k, :n_rows] = data.efc_force[:n_rows]
        if verify:
            _verify_rows(data, seg_rows[-1][1], fric_dofs)
            verify = False
        if b % check < b - a or b == n_steps:
            reason = _diverged(model, data, cfg.diverge_slip_rad)
            if reason:
                status, k_end = "diverged", b - 1
                message = f"diverged at t = {b * dt:.3f} s: {reason}"
                break
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    # Hinge positions integrate as q += dt v (semi-implicit Euler): rebuild them from the
    # logged speeds in the same order instead of copying qpos every step.
    Q[: k_end + 1] = np.cumsum(np.vstack([Q[:1], V[1 : k_end + 1] * dt]), axis=0)
    qpos_err = float(np.max(np.abs(Q[k_end] - data.qpos))) if status == "completed" else 0.0
    APP = _efficiency_torques(gbs, CON, V, con_init, nv)
    tr = _trace(dt, Q, V, F, APP, CON, EFC, seg_rows, fric_dofs, k_end, neq, nv)
    led = compute_ledger(tr, ix)
    led["qpos_rebuild_err_rad"] = qpos_err
    led["cpu_s"] = cpu
    return _finish(
        sol, design, model, cfg, plan, ix, tr, led, seg_rows, lock_hist, switches, status,
        message, wall, keep_trace, controller.name,
    )  # fmt: skip


def _command_table(model, ix: ModelIndex, plan, n_steps: int) -> np.ndarray:
    """Per-step ``ctrl`` rows; writes each driver's PD gains into its actuator's bias.

    A driver is the affine actuator ``k_t ctrl - kp theta - kv w``; with
    ``ctrl = I_ff + (kp theta_ref + kv w_ref) / k_t`` its force is
    ``k_t I_ff + kp (theta_ref - theta) + kv (w_ref - w)``.
    """
    tab = np.zeros((n_steps, model.nu))
    for i, ui in enumerate(ix.units):
        if ui.motor_act != i:
            raise ConfigError("model actuators", ui.motor_act, "the motors first, in unit order")
        mp = plan.motors.get(ui.name)
        if mp is None:
            raise ConfigError("plan.motors", sorted(plan.motors), f"a driver for {ui.name}")
        cmd = np.asarray(mp.current_ff_A, dtype=float)
        if cmd.shape != (n_steps,):
            raise ConfigError(f"plan.motors[{ui.name}].current_ff_A", cmd.shape, f"({n_steps},)")
        if mp.angle_ref_rad is not None:
            pd = mp.kp_N_m_rad * mp.angle_ref_rad + mp.kv_N_m_s_rad * mp.speed_ref_rad_s
            cmd = cmd + pd / ui.motor.k_t
        tab[:, ui.motor_act] = cmd
        model.actuator_biasprm[ui.motor_act, :3] = [0.0, -mp.kp_N_m_rad, -mp.kv_N_m_s_rad]
    return tab


class VoltageLimit:
    """The drivers' force range ``k_t I``: ``|I| <= I_nom`` and ``|R I + k_t w| <= U_max``.

    ``limit(w)`` writes the bounds for rotor speeds ``w`` (unit order, ``limit.motor_dofs``)
    into ``model.actuator_forcerange``; ``limit.near(w)`` says whether a rotor is close
    enough to the voltage limit to need that every step.

    Back-driven faster than the supply can oppose (``lo > hi``), the current is what full
    voltage against the back-EMF leaves (it may then exceed I_nom).
    """

    def __init__(self, model, ix: ModelIndex, margin_V: float):
        ms = [u.motor for u in ix.units]
        kt, R = np.array([m.k_t for m in ms]), np.array([m.R for m in ms])
        Umax, Inom = np.array([m.U_max for m in ms]), np.array([m.I_nom for m in ms])
        self.KI, self.A, self.B = kt * Inom, kt * Umax / R, kt * kt / R
        self.n = len(ms)
        self.fr = model.actuator_forcerange
        self.motor_dofs = np.array([u.motor_dof for u in ix.units])
        # Below this speed even I_nom leaves `margin_V` of the supply unused.
        self.w_near = np.maximum(Umax - margin_V - R * Inom, 0.0) / kt

    def near(self, w: np.ndarray) -> bool:
        """Whether a rotor runs close enough to the voltage limit to need every-step bounds."""
        return bool(np.any(np.abs(w) > self.w_near))

    def __call__(self, w: np.ndarray) -> None:
        hi = np.minimum(self.KI, self.A - self.B * w)
        self.fr[: self.n, 0] = np.minimum(np.maximum(-self.KI, -self.A - self.B * w), hi)
        self.fr[: self.n, 1] = hi


def apply_gearbox_torques(data: mujoco.MjData, terms) -> None:
    """Write the efficiency torques of :func:`gearbox_terms` into ``data.qfrc_applied``.

    From the constraint force of the previous step (one step of lag); call before each
    ``mj_step``. :func:`rollout` inlines the same lines in its loop.
    """
    qfc, qv, qa = data.qfrc_constraint, data.qvel, data.qfrc_applied
    for src, app, c, kf, kb in terms:
        T = c * qfc[src]
        qa[app] = T * (kf if T * qv[app] >= 0.0 else kb)


_index = model_index  # the names specta_mj.viewer.livesim used first
_gearboxes = gearbox_terms


def _copy_model(model: mujoco.MjModel) -> mujoco.MjModel:
    """A private copy (the run writes eq_data, ranges, gains into its model)."""
    import copy

    return copy.deepcopy(model)


_BAD_WARNINGS = {
    mujoco.mjtWarning.mjWARN_BADQACC: "the accelerations",
    mujoco.mjtWarning.mjWARN_BADQVEL: "the velocities",
    mujoco.mjtWarning.mjWARN_BADQPOS: "the positions",
    mujoco.mjtWarning.mjWARN_BADCTRL: "the controls",
}


def _diverged(model, data, tol: float) -> str:
    if not (np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))):
        return "NaN in the state"
    for w, what in _BAD_WARNINGS.items():
        if data.warning[w].number > 0:
            return f"MuJoCo found NaN, Inf or a huge value in {what}"
    act = np.flatnonzero(data.eq_active)
    if act.size:
        j1, j2 = model.eq_obj1id[act], model.eq_obj2id[act]
        q1 = data.qpos[model.jnt_qposadr[j1]]
        q2 = data.qpos[model.jnt_qposadr[j2]]
        err = np.abs(q1 - model.eq_data[act, 0] - model.eq_data[act, 1] * q2)
        i = int(np.argmax(err))
        if err[i] > tol:
            return f"equality {model.equality(int(act[i])).name} violated by {err[i]:.3g} rad"
    return ""


def _verify_rows(data, active: np.ndarray, fric_dofs: np.ndarray) -> None:
    """The trace assumes MuJoCo's row order: active equalities by id, then friction by dof."""
    m = len(active)
    typ, ids = data.efc_type, data.efc_id
    ok = (
        np.all(typ[:m] == mujoco.mjtConstraint.mjCNSTR_EQUALITY)
        and np.array_equal(ids[:m], active)
        and np.all(typ[m : m + len(fric_dofs)] == mujoco.mjtConstraint.mjCNSTR_FRICTION_DOF)
        and np.array_equal(ids[m : m + len(fric_dofs)], fric_dofs)
    )
    if not ok:
        raise RuntimeError(f"unexpected constraint rows {typ[: m + len(fric_dofs)]} "
                           f"{ids[: m + len(fric_dofs)]}")  # fmt: skip


def _efficiency_torques(gbs, CON, V, con_init, nv) -> np.ndarray:
    """The efficiency torques the loop applied, recomputed vectorised (same operations)."""
    n = CON.shape[0]
    APP = np.zeros((n, nv))
    prev = np.vstack([con_init[None, :], CON[:-1]])
    for src, app, c, kf, kb in gbs:
        T = c * prev[:, src]
        APP[:, app] = T * np.where(T * V[:n, app] >= 0.0, kf, kb)
    return APP


def _trace(dt, Q, V, F, APP, CON, EFC, seg_rows, fric_dofs, k_end, neq, nv) -> Trace:
    n = k_end
    eq_force = np.zeros((n, neq))
    fric = np.zeros((n, nv))
    bounds = [s[0] for s in seg_rows] + [n]
    for (k0, active, _), k1 in zip(seg_rows, bounds[1:], strict=True):
        k1 = min(k1, n)
        if k1 <= k0:
            continue
        m = len(active)
        eq_force[k0:k1, active] = EFC[k0:k1, :m]
        fric[k0:k1, fric_dofs] = EFC[k0:k1, m : m + len(fric_dofs)]
    return Trace(
        dt_s=dt, qpos=Q[: n + 1], qvel=V[: n + 1], actuator_force=F[:n], applied=APP[:n],
        constraint=CON[:n], eq_force=eq_force, friction_force=fric,
    )  # fmt: skip


def _finish(sol, design, model, cfg, plan, ix, tr, led, seg_rows, lock_hist, switches,
            status, message, wall, keep_trace, controller_name) -> RolloutResult:  # fmt: skip
    from specta_mj.design import design_to_dict

    dt = tr.dt_s
    n = tr.qpos.shape[0]  # instants 0..k_end
    t = np.arange(n) * dt
    eq_act, c0 = equality_history(seg_rows, n, model.neq)
    lock = np.zeros((n, len(design.ct_units), 3), dtype=np.int8)
    bounds = [h[0] for h in lock_hist] + [n]
    for (k0, arr), k1 in zip(lock_hist, bounds[1:], strict=True):
        lock[k0:k1] = arr
    ser = unit_series(tr, ix)
    cur, volt = ser["current_A"], ser["voltage_V"]
    link = tr.qpos[:, ix.link_dof]
    ref = sol.task.profile(t).theta
    err_deg = np.degrees(link - ref)
    wind = np.stack([tr.qpos[:, u.drum_dof] for u in ix.units if u.kind == "ct"], axis=1) \
        if design.ct_units else np.zeros((n, 0))  # fmt: skip
    slip = steady_slip(tr.qpos, ix, eq_act, c0, int(round(cfg.settle_s / dt)))
    idx = np.unique(np.r_[np.arange(0, n, cfg.log_stride), n - 1])
    sim_s = (n - 1) * dt
    ocp_total = float(sol.totals.get("energy_J", np.nan))
    e_total = float(led["totals"]["energy_J"])
    units_summary = []
    for i, u in enumerate(led["units"]):
        ocp_u = float(sol.unit(u["name"]).energy.get("energy_J", np.nan))
        units_summary.append(
            {"name": u["name"], "kind": u["kind"], "energy_J": u["energy_J"],
             "ocp_energy_J": ocp_u, "diff_J": u["energy_J"] - ocp_u,
             "joule_J": u["joule_J"], "friction_J": u["friction_J"],
             "gearing_J": u["gearing_J"], "hysteresis_J": u["hysteresis_J"],
             "clutch_slip_J": u["clutch_slip_J"],
             "max_abs_current_A": float(np.max(np.abs(cur[:, i]))),
             "max_abs_voltage_V": float(np.max(np.abs(volt[:, i])))}
        )  # fmt: skip
    summary = {
        "status": status,
        "message": message,
        "design": design.name,
        "controller": controller_name,
        "sim_s": sim_s,
        "steps": n - 1,
        "energy_J": e_total,
        "ocp_energy_J": ocp_total,
        "energy_no_regen_J": float(led["totals"]["energy_no_regen_J"]),
        "ocp_energy_no_regen_J": float(sol.totals.get("energy_no_regen_J", np.nan)),
        "rel_diff": (e_total - ocp_total) / abs(ocp_total) if ocp_total else float("nan"),
        "tracking_rms_deg": float(np.sqrt(np.mean(err_deg**2))),
        "tracking_max_deg": float(np.max(np.abs(err_deg))),
        "ledger_residual_J": led["residual_J"],
        "ledger_residual_rel": led["residual_rel"],
        "qpos_rebuild_err_rad": led["qpos_rebuild_err_rad"],
        "switches": switches,
        "max_steady_slip_rad": max(slip.values(), default=0.0),
        "clutch_torque_max_N_m": _clutch_torques(tr, ix),
        "steady_slip_rad": slip,
        "units": units_summary,
        "wall_s": wall,
        "steps_per_s": (n - 1) / wall if wall > 0 else float("inf"),
        "realtime_factor": sim_s / wall if wall > 0 else float("inf"),
        "cpu_s": led["cpu_s"],
        "realtime_factor_cpu": sim_s / led["cpu_s"] if led["cpu_s"] > 0 else float("inf"),
    }
    meta = {
        "design": design_to_dict(design),
        "design_fingerprint": design.fingerprint(),
        "task": task_to_dict(sol.task),
        "units": [u.name for u in ix.units],
        "ct_units": [u.name for u in design.ct_units],
        "joints": [model.joint(j).name for j in range(model.njnt)],
        "equalities": [model.equality(e).name for e in range(model.neq)],
        "actuators": [model.actuator(a).name for a in range(model.nu)],
        "dt_s": dt,
        "stride": cfg.log_stride,
        "status": status,
        "message": message,
        "model_cfg": asdict(cfg.model),
        "controller": controller_name,
        "summary": {k: val for k, val in summary.items() if k != "units"},
    }
    arrays = {
        "time_s": t[idx], "qpos": tr.qpos[idx], "qvel": tr.qvel[idx], "eq_active": eq_act[idx],
        "lock_state": lock[idx], "spring_wind_rad": wind[idx],
        **{k: val[idx] for k, val in ser.items()},
        "link_angle_rad": link[idx], "link_ref_rad": ref[idx],
    }  # fmt: skip
    log = RolloutLog(arrays=arrays, meta=meta, ledger=led)
    return RolloutResult(log=log, ledger=led, summary=summary, status=status, message=message,
                         trace=tr if keep_trace else None)  # fmt: skip


def _clutch_torques(tr: Trace, ix: ModelIndex) -> dict[str, float]:
    """Peak torque each clutch transmitted, on its drum side [N m] (the drum is joint 2).

    Clutches are rigid equalities: compare with the holding torque (2.83 N m, spec 4).
    """
    out = {}
    for e, name in enumerate(ix.eq_names):
        if name.endswith("/psi") or name.endswith("/gamma"):
            f = tr.eq_force[:, e]
            out[name] = float(np.max(np.abs(ix.eq_c1[e] * f))) if len(f) else 0.0
    return out
