"""The MuJoCo model builder: checked-in files, any design, physics of the parts, bad input."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from specta_mj import catalog, names
from specta_mj import physics as ph
from specta_mj.design_io import load_design, with_override
from specta_mj.exceptions import ConfigError
from specta_mj.mjcf import (
    FINGERPRINT_TEXT,
    GRAVITY,
    build_model,
    build_spec,
    check_names,
    joint_dof,
    load_model_xml,
    model_text,
    reference_files,
)
from specta_mj.parts import LoadCfg

ROOT = Path(__file__).resolve().parent.parent


def test_checked_in_mjcf_is_what_the_builder_produces():
    for rel, xml in reference_files().items():
        assert (ROOT / rel).read_text() == xml, f"{rel} is stale: run python -m specta_mj.mjcf"


def test_checked_in_files_compile_and_carry_every_name():
    m = load_model_xml(ROOT / "models/specta.xml")
    check_names(m, catalog.REFERENCE_SPECTA, "models/specta.xml")
    assert model_text(m, FINGERPRINT_TEXT) == catalog.REFERENCE_SPECTA.fingerprint()
    s = load_model_xml(ROOT / "scenes/stiff_pendulum.xml")
    check_names(s, catalog.STIFF_REFERENCE, "scenes/stiff_pendulum.xml")
    load_model_xml(ROOT / "scenes/specta_pendulum.xml")


@pytest.mark.parametrize(
    "design",
    [
        catalog.REFERENCE_SPECTA,
        load_design(ROOT / "scenes/bench_unit1.toml"),
        with_override(catalog.REFERENCE_SPECTA, "unit2.motor", "EC60flat"),
        catalog.STIFF_REFERENCE,
    ],
    ids=["reference", "bench", "unit2-EC60", "stiff"],
)
def test_builder_makes_a_model_for_any_design(design):
    m = build_model(design)
    check_names(m, design, "built")
    if design is catalog.STIFF_REFERENCE:
        assert m.nv == 2  # motor and link
    else:
        assert m.nv == 3 * len(design.ct_units) + 3  # + continuous motor, axis, link


def test_three_ct_units_and_mgl_change_the_model():
    d = catalog.REFERENCE_SPECTA
    three = type(d)(name="three", ct_units=(*d.ct_units, d.ct_units[1].__class__(
        name="unit4", motor=catalog.EC60FLAT, spring=catalog.SR89)),
        continuous=d.continuous, output_gearbox=d.output_gearbox)  # fmt: skip
    m = build_model(three, LoadCfg(MgL=20.0))
    check_names(m, three, "three")
    assert m.nu == 2 * 3 + 1


@pytest.mark.parametrize("mgl", [0.0, 10.0, 15.0, 20.0])
def test_link_inertia_and_gravity_torque(mgl):
    m = build_model(catalog.REFERENCE_SPECTA, LoadCfg(MgL=mgl))
    d = mujoco.MjData(m)
    link = joint_dof(m, names.LINK)
    for theta in (0.3, math.pi / 2, 2.5):
        d.qpos[m.jnt_qposadr[link]] = theta
        mujoco.mj_forward(m, d)
        # qfrc_bias is minus the gravity torque: MgL sin(theta) against lifting.
        assert d.qfrc_bias[link] == pytest.approx(mgl * math.sin(theta), rel=1e-9, abs=1e-12)
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    assert M[link, link] == pytest.approx(0.38, rel=1e-12)
    assert np.count_nonzero(M - np.diag(np.diag(M))) == 0


def test_rotor_inertia_and_friction_are_the_data_sheets():
    m = build_model(catalog.REFERENCE_SPECTA)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    for u in (*catalog.REFERENCE_SPECTA.ct_units, catalog.REFERENCE_SPECTA.continuous):
        j = joint_dof(m, names.motor(u.name))
        assert M[j, j] == pytest.approx(u.motor.J_m + u.gearbox.J_gb, rel=1e-9)
        assert m.dof_damping[j] == u.motor.nu


def test_spring_actuator_rising_region_and_flat():
    m = build_model(catalog.REFERENCE_SPECTA)
    d = mujoco.MjData(m)
    sp = catalog.SR89
    a = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, names.spring("unit1"))
    q = m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, names.drum("unit1"))]
    for wind in (0.0, 1.0, sp.rising_rad / 2, sp.rising_rad, 20.0, sp.full_rad - 0.1):
        d.qpos[q] = wind
        mujoco.mj_forward(m, d)
        # The spring pulls towards unwinding: torque on the drum is minus T_s(wind).
        assert -d.actuator_force[a] == pytest.approx(float(ph.spring_static_torque(sp, wind)))


def test_motor_model_matches_native_dcmotor_at_efficiency_one():
    """Our current-driven motor, replayed in voltage by MuJoCo's dcmotor, moves the same."""
    mot = catalog.EC60FLAT

    def rotor(spec):
        b = spec.worldbody.add_body(name="r")
        b.explicitinertial, b.mass, b.inertia = True, 0.05, [1e-10] * 3
        b.add_joint(name="r", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 1, 0],
                    armature=mot.J_m, damping=mot.nu)  # fmt: skip
        spec.option.disableflags = mujoco.mjtDisableBit.mjDSBL_EULERDAMP
        return spec

    ours = rotor(mujoco.MjSpec())
    a = ours.add_actuator(name="m", target="r", trntype=mujoco.mjtTrn.mjTRN_JOINT)
    a.gaintype, a.gainprm[0] = mujoco.mjtGain.mjGAIN_FIXED, mot.k_t
    native = rotor(mujoco.MjSpec())
    b = native.add_actuator(name="m", target="r", trntype=mujoco.mjtTrn.mjTRN_JOINT)
    b.set_to_dcmotor(motorconst=[mot.k_t, mot.k_t], resistance=mot.R)
    m1, m2 = ours.compile(), native.compile()
    d1, d2 = mujoco.MjData(m1), mujoco.MjData(m2)
    for k in range(2000):
        current = 3.0 * math.sin(2 * math.pi * k / 500)
        d1.ctrl[0] = current
        d2.ctrl[0] = float(ph.motor_voltage(mot, current, d2.qvel[0]))
        mujoco.mj_step(m1, d1)
        mujoco.mj_step(m2, d2)
        assert d2.actuator_force[0] == pytest.approx(mot.k_t * current, rel=1e-9, abs=1e-12)
    assert d2.qvel[0] == pytest.approx(d1.qvel[0], rel=1e-9)
    assert abs(d1.qvel[0]) > 1.0


def test_malformed_mjcf_names_the_file(tmp_path):
    bad = tmp_path / "broken.xml"
    bad.write_text("<mujoco><worldbody><body name='a'><joint type='hinge'/></body></worldbody")
    with pytest.raises(
        ConfigError, match=r"model = '.*broken\.xml' is invalid: allowed valid MJCF"
    ):
        load_model_xml(bad)
    with pytest.raises(ConfigError, match="an existing MJCF file"):
        load_model_xml(tmp_path / "nope.xml")


def test_missing_named_element_is_named(tmp_path):
    xml = (ROOT / "models/specta.xml").read_text()
    start = xml.index('<joint name="unit2/psi"')
    end = xml.index("/>", start) + 2
    path = tmp_path / "no_psi.xml"
    path.write_text(xml[:start] + xml[end:])
    m = load_model_xml(path)
    with pytest.raises(ConfigError, match=r"no_psi.xml: equality = 'unit2/psi' is invalid"):
        check_names(m, catalog.REFERENCE_SPECTA, "no_psi.xml")


def test_link_that_cannot_carry_mgl_is_refused():
    with pytest.raises(ConfigError, match=r"load.MgL = 40.0 is invalid"):
        build_spec(catalog.REFERENCE_SPECTA, LoadCfg(MgL=40.0))
    assert GRAVITY == 9.81
