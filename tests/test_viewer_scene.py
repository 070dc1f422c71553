"""Scene mapping and playback against a viser server on a free port (no browser)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
import viser
from test_viewer_fixtures import toy_model, toy_recording

from specta_mj.exceptions import ConfigError, SolutionFormatError
from specta_mj.viewer.charts import ChartSpec, TimeCharts, rollout_chart_specs
from specta_mj.viewer.layout import lock_engaged
from specta_mj.viewer.playback import Playback
from specta_mj.viewer.scene import (
    CLUTCH_OPEN_RGB,
    CLUTCH_RGB,
    CLUTCH_WIDTH_M,
    OPEN_OPACITY,
    PAWL_LIFT_M,
    RATCHET_OPEN_RGB,
    RATCHET_RGB,
    SpectaScene,
)


@pytest.fixture()
def server():
    s = viser.ViserServer(port=0, verbose=False)
    yield s
    s.stop()


def _scene(server, rec=None):
    rec = rec or toy_recording()
    return SpectaScene(server, toy_model(), rec.ct_names, rec.spring_full_rad), rec


def test_lock_engaged_follows_spec_conventions():
    # Clutches engage at 1, the ratchet holds at lambda = 0.
    modes = np.array([(0, 0, 0), (1, 1, 0), (0, 1, 1)])
    assert lock_engaged(modes).tolist() == [
        [False, True, False],
        [True, False, False],
        [False, False, True],
    ]


def test_body_poses_follow_qpos(server):
    scene, rec = _scene(server)
    model = scene.model
    data = mujoco.MjData(model)
    k = rec.n_frames - 1
    scene.update(rec.qpos[k], rec.lock_state[k], rec.spring_wind_rad[k])
    data.qpos[:] = rec.qpos[k]
    mujoco.mj_kinematics(model, data)
    link = model.body("link").id
    groups = [g for g in scene.bodies._mesh_groups if link in g.body_ids]
    assert groups, "the link's geometry is a batched handle"
    for g in groups:
        row = list(g.body_ids).index(link)
        wxyz = np.asarray(g.handle.batched_wxyzs)[row]
        # Link at 90 deg about y: quaternion (cos 45, 0, sin 45, 0) up to sign.
        assert abs(abs(np.dot(wxyz, data.xquat[link])) - 1.0) < 1e-5
        assert np.allclose(np.asarray(g.handle.batched_positions)[row], data.xpos[link], atol=1e-6)
    assert abs(rec.qpos[k, 0] - np.pi / 2) < 1e-9


def test_lock_colours_and_shapes_show_each_mode(server):
    scene, _ = _scene(server)
    locks = np.array([(1, 1, 0), (0, 0, 0)])  # unit1 charging, unit2 locked
    scene.update(np.zeros(scene.model.nq), locks, np.zeros(2))
    # Clutches in order unit1 psi, unit1 gamma, unit2 psi, unit2 gamma.
    colors = np.asarray(scene.clutches.batched_colors).tolist()
    assert colors == [list(CLUTCH_RGB)] + [list(CLUTCH_OPEN_RGB)] * 3
    width = np.asarray(scene.clutches.batched_scales)[:, 2]
    assert width.tolist() == pytest.approx([CLUTCH_WIDTH_M] + [CLUTCH_WIDTH_M / 2] * 3)
    assert np.asarray(scene.clutches.batched_opacities).tolist() == pytest.approx(
        [1.0, OPEN_OPACITY, OPEN_OPACITY, OPEN_OPACITY]
    )
    pawl_colors = np.asarray(scene.pawls.batched_colors).tolist()
    assert pawl_colors == [list(RATCHET_OPEN_RGB), list(RATCHET_RGB)]
    lift = np.asarray(scene.pawls.batched_positions) - scene.lock_sites[:, 1]
    assert np.allclose(lift, [[0, 0, -PAWL_LIFT_M], [0, 0, 0]])


def test_wind_bar_height_is_wind_over_full_length(server):
    scene, rec = _scene(server)
    wind = np.array([0.25, 1.0]) * rec.spring_full_rad
    scene.update(np.zeros(scene.model.nq), np.zeros((2, 3)), wind)
    scales = np.asarray(scene.wind_bars.batched_scales)
    assert scales[:, 2] == pytest.approx([0.25, 1.0])
    # Over-wound readings are clamped to the gauge, never drawn past it.
    scene.update(np.zeros(scene.model.nq), np.zeros((2, 3)), 2 * wind)
    assert np.asarray(scene.wind_bars.batched_scales)[:, 2] == pytest.approx([0.5, 1.0])


def test_slider_seeks_and_play_advances_with_speed(server):
    scene, rec = _scene(server)
    pb = Playback(server, scene, rec)
    pb.time_slider.value = 7.0  # what a browser drag does on the server side
    assert pb.frame == rec.frame_at(7.0)
    assert rec.modes(pb.frame) == "DL"
    assert "CONNECTED" in pb.status.content and "t = 7.000 s" in pb.status.content
    assert pb.charts.cursor_s == pytest.approx(7.0)
    pb.seek(1.0)
    pb.speed_dropdown.value = "2x"
    pb.set_playing(True)
    pb.tick(0.5)
    assert pb.t_s == pytest.approx(2.0) and pb.frame == rec.frame_at(2.0)
    pb.set_playing(False)  # pausing brings the panel and the slider to the frame shown
    assert pb.time_slider.value == pytest.approx(rec.time_s[pb.frame])
    assert f"t = {rec.time_s[pb.frame]:.3f} s" in pb.status.content
    pb.tick(0.5)
    assert pb.t_s == pytest.approx(2.0)


def test_playback_wraps_at_the_end(server):
    scene, rec = _scene(server)
    pb = Playback(server, scene, rec, charts=False)
    pb.seek(9.5)
    pb.set_playing(True)
    pb.tick(1.0)
    assert pb.t_s == pytest.approx(0.5)


def test_chart_cursor_is_a_vertical_line_at_the_time(server):
    rec = toy_recording()
    charts = TimeCharts(server, rec.time_s, rec.unit_names, rollout_chart_specs(rec), 50)
    charts.set_cursor(3.3)
    t, *cols = charts.handles[1].data
    cursor = cols[-1]
    # On its [0, 1] scale the cursor rises from bottom to top at t = 3.3 s only.
    (hit,) = np.nonzero((cursor >= 0) & (cursor <= 1))
    assert len(hit) == 2 and np.all(t[hit] == pytest.approx(3.3))
    assert cursor[hit].tolist() == [0.0, 1.0]
    assert np.all(cursor[: hit[0]] < 0) and np.all(cursor[hit[1] + 1 :] > 1)
    assert np.all(np.diff(t) >= 0)
    # The unit curves pass through the cursor at their interpolated value.
    assert cols[0][hit[0]] == pytest.approx(np.sin(3.3), abs=0.05)


def test_recording_rejects_inconsistent_shapes():
    rec = toy_recording(T=11)
    with pytest.raises(SolutionFormatError, match=r"'power_W' has shape \(11, 2\), expected"):
        type(rec)(**{**rec.__dict__, "power_W": rec.power_W[:, :2]})
    with pytest.raises(SolutionFormatError, match="not strictly increasing"):
        type(rec)(**{**rec.__dict__, "time_s": rec.time_s[::-1].copy()})


def test_overlays_sit_on_the_reference_models_locks(server):
    from specta_mj import catalog
    from specta_mj.task import TaskCfg
    from specta_mj.viewer.layout import lock_sites
    from specta_mj.viewer.source import model_for

    design = catalog.REFERENCE_SPECTA
    model = model_for(design, TaskCfg().load)
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    sites = lock_sites(model, ("unit1", "unit2"))
    for i, u in enumerate(("unit1", "unit2")):
        drum = data.xpos[model.body(f"{u}/drum").id]
        motor = data.xpos[model.body(f"{u}/motor").id]
        pulley = data.xpos[model.body(f"{u}/pulley").id]
        psi, lam, gamma = sites[i]
        # Along the shafts (y): motor | psi | drum | gamma | pulley; the pawl under the drum.
        assert motor[1] < psi[1] < drum[1] < gamma[1] < pulley[1]
        assert lam[2] < drum[2] and lam[1] == pytest.approx(drum[1])
    scene = SpectaScene(server, model, ("unit1", "unit2"), np.full(2, 20 * np.pi))
    assert np.allclose(
        np.asarray(scene.clutches.batched_positions), sites[:, [0, 2]].reshape(-1, 3)
    )


def test_quality_switch_turns_shadows_and_ambient_light_off(server):
    scene, rec = _scene(server)
    pb = Playback(server, scene, rec, charts=False)
    (grid,) = scene.floors
    assert grid.visible
    pb.quality_checkbox.value = False
    assert not scene.full_quality
    assert all(not g.handle.cast_shadow for g in scene.bodies._mesh_groups)
    assert not grid.visible
    pb.quality_checkbox.value = True
    assert all(g.handle.cast_shadow for g in scene.bodies._mesh_groups)
    assert grid.visible


def test_chart_specs_cover_units_springs_and_link():
    rec = toy_recording()
    specs = rollout_chart_specs(rec)
    titles = [s.title for s in specs]
    assert titles[:4] == [
        "Motor torque [N m]",
        "Motor current [A]",
        "Electrical power U I [W]",
        "Cumulative electrical energy [J]",
    ]
    wind = specs[titles.index("Spring wind [turns]")]
    assert wind.labels == ("unit1", "unit2")
    assert wind.values[:, 0].max() == pytest.approx(5.0)  # half of the 10-turn spring
    link = specs[titles.index("Link angle [deg]")]
    assert link.labels == ("link",) and link.values[-1, 0] == pytest.approx(90.0)
    with pytest.raises(ConfigError, match="chart 'x' labels"):
        ChartSpec(title="x", values=np.zeros((3, 2)), labels=("only one",))
