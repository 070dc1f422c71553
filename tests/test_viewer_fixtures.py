"""Small inline MJCF model and synthetic rollouts for the viewer tests (no issue-3 code)."""

from __future__ import annotations

import mujoco
import numpy as np

from specta_mj.viewer.recording import Recording

PENDULUM_XML = """
<mujoco model="toy_specta">
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1" pos="0 0 -0.6" rgba="0.9 0.9 0.9 1"/>
    <body name="link" pos="0 0 0">
      <joint name="link" type="hinge" axis="0 1 0"/>
      <geom type="capsule" fromto="0 0 0 0 0 -0.4" size="0.02" rgba="0.2 0.6 0.9 1"/>
      <geom type="sphere" pos="0 0 -0.4" size="0.05" rgba="0.9 0.4 0.1 1"/>
    </body>
    <body name="drum1" pos="-0.2 -0.05 0">
      <joint name="drum1" type="hinge" axis="0 1 0"/>
      <geom type="cylinder" size="0.03 0.01" euler="90 0 0" rgba="0.5 0.5 0.5 1"/>
      <geom type="box" pos="0.02 0 0" size="0.01 0.012 0.004" rgba="0.1 0.1 0.1 1"/>
    </body>
    <body name="drum2" pos="-0.2 0.05 0">
      <joint name="drum2" type="hinge" axis="0 1 0"/>
      <geom type="cylinder" size="0.03 0.01" euler="90 0 0" rgba="0.5 0.5 0.5 1"/>
      <geom type="box" pos="0.02 0 0" size="0.01 0.012 0.004" rgba="0.1 0.1 0.1 1"/>
    </body>
  </worldbody>
</mujoco>
"""

UNITS = ("unit1", "unit2", "unit3")
FULL_RAD = 10 * 2 * np.pi


def toy_model() -> mujoco.MjModel:
    """A pendulum link and two spring drums, each on a hinge."""
    return mujoco.MjModel.from_xml_string(PENDULUM_XML)


def toy_recording(T: int = 501, duration_s: float = 10.0) -> Recording:
    """A rollout of the toy model: link swings to 90 deg, unit1 charges then connects."""
    t = np.linspace(0.0, duration_s, T)
    x = t / duration_s
    link = 0.5 * np.pi * (10 * x**3 - 15 * x**4 + 6 * x**5)
    lock = np.zeros((T, 2, 3), dtype=int)
    lock[x < 0.3, 0] = (1, 1, 0)  # charging
    lock[(x >= 0.3) & (x < 0.6), 0] = (0, 0, 0)  # locked
    lock[x >= 0.6, 0] = (0, 1, 1)  # connected
    lock[:, 1] = (0, 0, 0)
    wind = np.zeros((T, 2))
    wind[:, 0] = np.interp(x, [0, 0.3, 0.6, 1.0], [0.0, 0.5, 0.5, 0.1]) * FULL_RAD
    qpos = np.stack([link, wind[:, 0], wind[:, 1]], axis=1)
    current = np.stack([np.sin(t), 0.5 * np.cos(t), 0.1 * t], axis=1)
    power = current**2
    energy = np.concatenate([np.zeros((1, 3)), np.cumsum(power[1:] * np.diff(t)[:, None], 0)])
    return Recording(
        time_s=t,
        qpos=qpos,
        lock_state=lock,
        spring_wind_rad=wind,
        spring_full_rad=np.array([FULL_RAD, FULL_RAD]),
        unit_names=UNITS,
        current_A=current,
        motor_torque_N_m=0.05 * current,
        power_W=power,
        energy_J=energy,
        link_angle_rad=link,
    )


def reference_log(T: int = 2001):
    """A format-valid rollout log of the reference design (synthetic, kinematically simple).

    The link follows the reference task; unit1 charges for the first 6.25 s, then drives
    the link (connected) until it is recharged; unit2 stays locked. Not a simulation: the
    viewer only needs consistent shapes and names.
    """
    from specta_mj import catalog, names
    from specta_mj.design import design_to_dict
    from specta_mj.rollout_log import RolloutLog
    from specta_mj.solution import task_to_dict
    from specta_mj.task import TaskCfg
    from specta_mj.viewer.source import model_for

    design = catalog.REFERENCE_SPECTA
    task = TaskCfg()
    model = model_for(design, task.load)
    t = np.linspace(0.0, task.duration, T)
    prof = task.profile(t)
    n_ct = len(design.ct_units)
    seg = np.minimum((t / task.duration * 8).astype(int), 7)
    lock = np.zeros((T, n_ct, 3), dtype=np.int8)
    lock[:, 0] = np.where(((seg == 0) | (seg == 7))[:, None], (1, 1, 0), (0, 1, 1))
    rising = design.ct_units[0].spring.rising_rad
    charge = rising + 10 * prof.theta.max()
    wind = np.zeros((T, n_ct))
    wind[:, 0] = np.where(seg == 0, rising + (charge - rising) * t / (task.duration / 8), 0)
    conn = seg > 0
    wind[conn, 0] = charge - 10 * prof.theta[conn]
    wind[:, 1] = design.ct_units[1].spring.rising_rad
    qpos = np.zeros((T, model.nq))

    def col(joint):
        return model.jnt_qposadr[model.joint(joint).id]

    qpos[:, col(names.LINK)] = prof.theta
    qpos[:, col(names.OUTPUT_AXIS)] = 10 * prof.theta
    qpos[:, col(names.motor("unit3"))] = 109 * 10 * prof.theta
    for i, u in enumerate(("unit1", "unit2")):
        qpos[:, col(names.drum(u))] = wind[:, i]
        qpos[:, col(names.pulley(u))] = -10 * prof.theta
    n_units = n_ct + 1
    torque = np.stack([np.full(T, 0.3), np.zeros(T), prof.torque / 10 / 109 / 0.59], axis=1)
    current = torque / np.array([0.0525, 0.0135, 0.0135])
    power = 0.3 * current**2
    energy = np.concatenate([np.zeros((1, n_units)), np.cumsum(power[1:] * np.diff(t)[:, None], 0)])
    arrays = {
        "time_s": t,
        "qpos": qpos,
        "qvel": np.gradient(qpos, t, axis=0),
        "eq_active": np.ones((T, model.neq), dtype=np.uint8),
        "lock_state": lock,
        "spring_wind_rad": wind,
        "current_A": current,
        "voltage_V": 0.3 * current,
        "power_W": power,
        "motor_torque_N_m": torque,
        "motor_speed_rad_s": np.zeros((T, n_units)),
        "energy_J": energy,
        "link_angle_rad": prof.theta,
        "link_ref_rad": prof.theta,
    }
    meta = {
        "design": design_to_dict(design),
        "design_fingerprint": design.fingerprint(),
        "task": task_to_dict(task),
        "units": design.unit_names,
        "ct_units": [u.name for u in design.ct_units],
        "dt_s": 1e-3,
        "stride": 25,
        "status": "completed",
        "message": "synthetic log for the viewer tests",
        "model_cfg": {},
    }
    return RolloutLog(arrays=arrays, meta=meta, ledger={})
