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
