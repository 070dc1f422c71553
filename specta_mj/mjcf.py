"""The MuJoCo model of a SPECTA build (or its stiff twin), built with ``mujoco.MjSpec``.

Every rotating part is a body hanging from the world on its own hinge (all axes along +y),
so the mass matrix is constant and diagonal and the drivetrain exists only as joint
equalities (``q1 = c0 + c1 q2``, joint reference angles 0):

* CT unit: ``motor`` (armature = rotor + gearbox inertia, damping ``nu``) --psi--> ``drum``
  (``motor = c0 + n drum``) --gamma--> ``pulley`` (``pulley = c0 - drum``) --belt-->
  ``output_axis`` (``axis = pulley``). The spring is a custom actuator on the drum; the
  ratchet and the safety stop at fully unwound are the drum's lower joint limit; spring
  hysteresis is the drum's ``frictionloss``.
* continuous unit: ``motor`` --gear--> ``output_axis`` (``motor = c0 + n axis``).
* ``output_axis`` --output_gearbox--> ``link`` (``axis = c0 + n_out link``); the link has
  inertia ``J_out`` about its hinge, damping ``nu_out`` and its centre of mass ``link_com_m``
  below the hinge with mass ``MgL / (g link_com_m)``, so gravity gives ``MgL sin(theta)``.

Each gear equality has the fast side as its first joint: MuJoCo's constraint softness uses
the sum of both joints' inverse inertias, which with the ratio on the first joint would
over-soften a high-ratio gearbox (1e-4 rad of steady slip instead of < 1e-6).

Gearbox efficiency is not in the model (MuJoCo has none): :mod:`specta_mj.cosim` applies it.
Assumptions where the spec is silent (drum, pulley, axis inertia, constraint softness) are
the fields of :class:`ModelCfg`; ``docs/cosim.md`` explains them.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

import mujoco

from specta_mj import names
from specta_mj import validate as v
from specta_mj.design import SpectaDesign, StiffDesign
from specta_mj.exceptions import ConfigError
from specta_mj.parts import LoadCfg

GRAVITY = 9.81
"""Gravitational acceleration of the model [m/s^2]."""
_Y2Z = [math.sqrt(0.5), -math.sqrt(0.5), 0.0, 0.0]  # rotates a geom's z axis onto +y
_GREY, _STEEL, _BLUE = [0.25, 0.25, 0.28, 1], [0.75, 0.77, 0.8, 1], [0.2, 0.35, 0.7, 1]
_ORANGE, _GREEN, _RED = [0.95, 0.55, 0.1, 1], [0.2, 0.65, 0.3, 1], [0.8, 0.15, 0.15, 1]
_BELT = [0.1, 0.1, 0.1, 1]


@dataclass(frozen=True, kw_only=True)
class ModelCfg:
    """Physical assumptions of the model that the spec leaves open (see docs/cosim.md)."""

    timestep_s: float = 1e-3
    """Simulation step [s]."""
    drum_inertia: float = 1e-4
    """Spring drum inertia about its axis [kg m^2] (assumed: a 90 mm aluminium drum)."""
    pulley_inertia: float = 5e-5
    """Belt pulley inertia, per CT unit [kg m^2] (assumed: 60 mm, 16 mm wide, aluminium)."""
    axis_inertia: float = 1.5e-4
    """Output axis with its pulleys [kg m^2] (assumed)."""
    link_com_m: float = 0.1
    """Distance hinge - link centre of mass [m]; the mass follows from MgL."""
    constraint_solref: tuple[float, float] = (0.002, 1.0)
    """solref of clutches, belts, gears, ratchet and stops (timeconst [s], dampratio)."""
    constraint_solimp: tuple[float, float, float] = (0.9999, 0.9999, 0.001)
    """solimp of the same constraints (dmin, dmax, width [rad])."""
    hysteresis: float | None = None
    """Spring hysteresis fraction written into the model; None: each spring's data value."""

    def __post_init__(self) -> None:
        v.positive("timestep_s", self.timestep_s)
        for f in ("drum_inertia", "pulley_inertia", "axis_inertia"):
            v.positive(f, getattr(self, f))
        v.non_negative("link_com_m", self.link_com_m)
        v.positive("constraint_solref[0]", self.constraint_solref[0])
        if self.hysteresis is not None:
            v.in_range("hysteresis", self.hysteresis, 0.0, 0.99)


def _hinge(body: mujoco.MjsBody, name: str, armature: float = 0.0, damping: float = 0.0):
    return body.add_joint(
        name=name,
        type=mujoco.mjtJoint.mjJNT_HINGE,
        axis=[0, 1, 0],
        armature=armature,
        damping=damping,
    )


def _body(parent: mujoco.MjsBody, name: str, pos, inertia_axis: float) -> mujoco.MjsBody:
    """A body spinning about +y with the given inertia about that axis (tiny elsewhere)."""
    b = parent.add_body(name=name, pos=list(pos))
    b.explicitinertial = True
    b.mass = 0.05
    b.ipos = [0, 0, 0]
    b.inertia = [inertia_axis, inertia_axis, inertia_axis]
    return b


def _cyl(body, radius: float, half_len: float, y: float, rgba, name: str = "") -> None:
    body.add_geom(
        name=name,
        type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[radius, half_len, 0],
        pos=[0, y, 0],
        quat=_Y2Z,
        rgba=rgba,
    )


def _box(body, half, pos, rgba, name: str = "") -> None:
    body.add_geom(
        name=name, type=mujoco.mjtGeom.mjGEOM_BOX, size=list(half), pos=list(pos), rgba=rgba
    )


def _joint_eq(spec, name: str, j1: str, j2: str, c1: float, active: bool, cfg: ModelCfg):
    """Equality ``j1 = c0 + c1 * j2`` (c0 = 0 in the file; the co-simulation resets it)."""
    spec.add_equality(
        name=name,
        type=mujoco.mjtEq.mjEQ_JOINT,
        name1=j1,
        name2=j2,
        data=[0.0, c1] + [0.0] * 10,
        active=active,
        solref=list(cfg.constraint_solref),
        solimp=list(cfg.constraint_solimp) + [0.5, 2.0],
    )


def _motor_actuator(spec, unit: str, motor) -> None:
    """Current-driven motor: force = k_t * ctrl + bias (PD terms, set by the controller)."""
    a = spec.add_actuator(name=names.motor(unit), target=names.motor(unit))
    a.trntype = mujoco.mjtTrn.mjTRN_JOINT
    a.gaintype = mujoco.mjtGain.mjGAIN_FIXED
    a.gainprm[0] = motor.k_t
    a.biastype = mujoco.mjtBias.mjBIAS_AFFINE
    a.forcelimited = True
    a.forcerange = [-motor.k_t * motor.I_nom, motor.k_t * motor.I_nom]


def _spring_actuator(spec, unit: str, spring) -> None:
    """Constant-torque spring: ``-T_spring * clip(wind / rising_rad, 0, 1)`` on the drum.

    The affine bias gives the rising slope, the force range clamps it flat at T_spring.
    """
    a = spec.add_actuator(name=names.spring(unit), target=names.drum(unit))
    a.trntype = mujoco.mjtTrn.mjTRN_JOINT
    a.gaintype = mujoco.mjtGain.mjGAIN_FIXED
    a.gainprm[0] = 0.0
    a.biastype = mujoco.mjtBias.mjBIAS_AFFINE
    if spring.rising_rad > 0:
        a.biasprm[1] = -spring.T_spring / spring.rising_rad
    else:
        a.biasprm[0] = -spring.T_spring
    a.forcelimited = True
    a.forcerange = [-spring.T_spring, 0.0]


FINGERPRINT_TEXT = "design_fingerprint"
"""Custom text element holding the fingerprint of the design a model was built from."""
LOAD_TEXT = "load"
"""Custom text element holding the load (J_out, nu_out, MgL) as JSON."""


def _base_spec(cfg: ModelCfg, design, load: LoadCfg) -> mujoco.MjSpec:
    spec = mujoco.MjSpec()
    spec.modelname = design.name
    spec.add_text(name=FINGERPRINT_TEXT, data=design.fingerprint())
    spec.add_text(name=LOAD_TEXT, data=json.dumps(asdict(load), sort_keys=True))
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
    spec.compiler.degree = False
    o = spec.option
    o.timestep = cfg.timestep_s
    o.integrator = mujoco.mjtIntegrator.mjINT_EULER
    o.solver = mujoco.mjtSolver.mjSOL_NEWTON
    o.iterations = 50
    o.tolerance = 1e-12
    o.gravity = [0, 0, -GRAVITY]
    # No contacts (the drivetrain is all equalities); explicit damping keeps the discrete
    # energy balance exact (the ledger); no silent reset on divergence (we report it).
    o.disableflags = (
        mujoco.mjtDisableBit.mjDSBL_CONTACT
        | mujoco.mjtDisableBit.mjDSBL_EULERDAMP
        | mujoco.mjtDisableBit.mjDSBL_AUTORESET
        | mujoco.mjtDisableBit.mjDSBL_ISLAND  # one island anyway; skipping discovery is faster
    )
    return spec


def _add_link(spec, load: LoadCfg, cfg: ModelCfg, pos) -> None:
    L = cfg.link_com_m if load.MgL > 0 else 0.0
    mass = load.MgL / (GRAVITY * L) if L > 0 else 1.0
    I_com = load.J_out - mass * L * L
    if I_com <= 0:
        raise ConfigError(
            "load.MgL", load.MgL, f"< {load.J_out * GRAVITY / L:.3g} N m for J_out "
            f"{load.J_out:g} kg m^2 with link_com_m {L:g} m (or a smaller link_com_m)"
        )  # fmt: skip
    link = spec.worldbody.add_body(name=names.LINK, pos=list(pos))
    link.explicitinertial = True
    link.mass = mass
    link.ipos = [0, 0, -L]
    link.inertia = [I_com, I_com, I_com]
    _hinge(link, names.LINK, damping=load.nu_out)
    _cyl(link, 0.03, 0.02, 0.0, _STEEL, "link_hub")
    link.add_geom(
        name="link_bar",
        type=mujoco.mjtGeom.mjGEOM_CAPSULE,
        fromto=[0, 0.03, 0, 0, 0.03, -0.35],
        size=[0.015, 0, 0],
        rgba=_RED,
    )
    link.add_geom(
        name="link_bob", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.05, 0, 0],
        pos=[0, 0.03, -0.35], rgba=_RED,
    )  # fmt: skip


def _add_motor_body(spec, unit: str, unit_cfg, pos, cfg: ModelCfg) -> None:
    """Rotor body (the armature carries rotor + gearbox inertia) and static housings."""
    m = unit_cfg.motor
    x, y, z = pos
    b = _body(spec.worldbody, names.motor(unit), pos, 1e-10)
    _hinge(b, names.motor(unit), armature=unit_cfg.J_motor_side - 1e-10, damping=m.nu)
    _cyl(b, 0.004, 0.04, 0.0, _STEEL)
    _box(b, [0.012, 0.003, 0.002], [0, -0.045, 0], _ORANGE)  # rotation marker
    w = spec.worldbody
    w.add_geom(
        name=f"{unit}/motor_housing", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[0.03, 0.022, 0], pos=[x, y - 0.02, z], quat=_Y2Z, rgba=_GREY,
    )  # fmt: skip
    if unit_cfg.gearbox.n != 1.0:
        w.add_geom(
            name=f"{unit}/gearbox_housing", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[0.022, 0.012, 0], pos=[x, y + 0.014, z], quat=_Y2Z, rgba=_BLUE,
        )  # fmt: skip


def _add_ct_unit(spec, unit, y: float, z_unit: float, z_axis: float, cfg: ModelCfg) -> None:
    u = unit.name
    sp = unit.spring
    _add_motor_body(spec, u, unit, (0, y - 0.07, z_unit), cfg)
    drum = _body(spec.worldbody, names.drum(u), (0, y, z_unit), cfg.drum_inertia)
    hyst = sp.hysteresis if cfg.hysteresis is None else cfg.hysteresis
    j = _hinge(drum, names.drum(u))
    j.frictionloss = hyst * sp.T_spring
    j.limited = mujoco.mjtLimited.mjLIMITED_TRUE
    j.range = [0.0, sp.full_rad]
    j.solref_limit = list(cfg.constraint_solref)
    j.solimp_limit = list(cfg.constraint_solimp) + [0.5, 2.0]
    j.solref_friction = list(cfg.constraint_solref)
    j.solimp_friction = list(cfg.constraint_solimp) + [0.5, 2.0]
    _cyl(drum, 0.026, 0.004, -0.028, _ORANGE, names.psi_disc(u))
    _cyl(drum, 0.045, 0.016, 0.0, _STEEL, f"{u}/drum")
    _cyl(drum, 0.038, 0.0165, 0.0, _GREEN, f"{u}/spring_coil")
    _cyl(drum, 0.026, 0.004, 0.026, _ORANGE, names.gamma_disc_in(u))
    _box(drum, [0.006, 0.017, 0.006], [0.04, 0, 0], _RED)  # wind marker
    drum.add_site(name=f"{u}/{names.SPRING_MARKER}", pos=[0.045, 0, 0], size=[0.005, 0, 0])
    w = spec.worldbody
    w.add_geom(
        name=names.ratchet_pawl(u), type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[0.008, 0.01, 0.015], pos=[0.0, y, z_unit - 0.06], rgba=_GREY,
    )  # fmt: skip
    # Motor-side clutch disc sits on the gearbox output; drawn on the housing side.
    w.add_geom(
        name=names.psi_disc_in(u), type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[0.026, 0.004, 0], pos=[0, y - 0.036, z_unit], quat=_Y2Z, rgba=_ORANGE,
    )  # fmt: skip
    pul = _body(spec.worldbody, names.pulley(u), (0, y + 0.05, z_unit), cfg.pulley_inertia)
    _hinge(pul, names.pulley(u))
    _cyl(pul, 0.026, 0.004, -0.016, _ORANGE, names.gamma_disc_out(u))
    _cyl(pul, 0.03, 0.008, 0.0, _STEEL, f"{u}/pulley")
    _box(pul, [0.005, 0.009, 0.004], [0.027, 0, 0], _RED)
    for x in (-0.03, 0.03):  # the belt's two straight runs (static drawing)
        w.add_geom(
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.002, 0.007, (z_axis - z_unit) / 2],
            pos=[x, y + 0.05, (z_axis + z_unit) / 2],
            rgba=_BELT,
        )


def build_spec(
    design: SpectaDesign | StiffDesign, load: LoadCfg | None = None, cfg: ModelCfg | None = None
) -> mujoco.MjSpec:
    """MjSpec of a SPECTA build (or a stiff design) driving the pendulum ``load``.

    Args:
        design: Any catalog or TOML design; every unit becomes bodies, joints, equalities
            and actuators named by :mod:`specta_mj.names`.
        load: The link; default the reference pendulum.
        cfg: Modelling assumptions; default :class:`ModelCfg`.

    Raises:
        ConfigError: a load the link geometry cannot represent (see ``link_com_m``).
    """
    load = load or LoadCfg()
    cfg = cfg or ModelCfg()
    if isinstance(design, StiffDesign):
        return _build_stiff(design, load, cfg)
    spec = _base_spec(cfg, design, load)
    z_axis, z_unit = 0.30, 0.12
    n_ct = len(design.ct_units)
    y_ct = [0.14 * (i + 1) for i in range(n_ct)]
    y_end = (y_ct[-1] if y_ct else 0.0) + 0.14
    axis = _body(spec.worldbody, names.OUTPUT_AXIS, (0, 0, z_axis), cfg.axis_inertia)
    _hinge(axis, names.OUTPUT_AXIS)
    axis.add_geom(
        name="output_axis_shaft", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[0.008, (y_end + 0.08) / 2, 0], pos=[0, (y_end - 0.08) / 2, 0], quat=_Y2Z,
        rgba=_STEEL,
    )  # fmt: skip
    _box(axis, [0.012, 0.01, 0.003], [0.0, -0.05, 0.01], _RED)
    for unit, y in zip(design.ct_units, y_ct, strict=True):
        _cyl(axis, 0.03, 0.008, y + 0.05, _STEEL, f"{unit.name}/axis_pulley")
        _add_ct_unit(spec, unit, y, z_unit, z_axis, cfg)
    cont = design.continuous
    _add_motor_body(spec, cont.name, cont, (0, -0.14, z_axis), cfg)
    # Actuators: every motor first (CT units, then the continuous unit), then the springs.
    for unit in design.ct_units:
        _motor_actuator(spec, unit.name, unit.motor)
    _motor_actuator(spec, cont.name, cont.motor)
    for unit in design.ct_units:
        _spring_actuator(spec, unit.name, unit.spring)
    og = design.output_gearbox
    spec.worldbody.add_geom(
        name="output_gearbox_housing", type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[0.04, 0.03, 0.04], pos=[0, y_end, z_axis], rgba=_BLUE,
    )  # fmt: skip
    _add_link(spec, load, cfg, (0, y_end + 0.05, z_axis))
    for unit in design.ct_units:
        u = unit.name
        _joint_eq(spec, names.psi(u), names.motor(u), names.drum(u), unit.gearbox.n, False, cfg)
        _joint_eq(spec, names.gamma(u), names.pulley(u), names.drum(u), -1.0, False, cfg)
        _joint_eq(spec, names.belt(u), names.OUTPUT_AXIS, names.pulley(u), 1.0, True, cfg)
    _joint_eq(
        spec, names.gear(cont.name), names.motor(cont.name), names.OUTPUT_AXIS,
        cont.gearbox.n, True, cfg,
    )  # fmt: skip
    _joint_eq(spec, names.OUTPUT_GEARBOX, names.OUTPUT_AXIS, names.LINK, og.n, True, cfg)
    return spec


def _build_stiff(design: StiffDesign, load: LoadCfg, cfg: ModelCfg) -> mujoco.MjSpec:
    spec = _base_spec(cfg, design, load)
    u = names.STIFF_UNIT
    _add_motor_body(spec, u, design, (0, -0.1, 0.3), cfg)
    _motor_actuator(spec, u, design.motor)
    _add_link(spec, load, cfg, (0, 0.05, 0.3))
    _joint_eq(spec, names.gear(u), names.motor(u), names.LINK, design.gearbox.n, True, cfg)
    return spec


def add_scenery(spec: mujoco.MjSpec) -> mujoco.MjSpec:
    """Floor, light and a camera for viewing (no physics: contacts are disabled)."""
    spec.worldbody.add_geom(
        name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[1, 1, 0.05],
        pos=[0, 0.3, -0.15], rgba=[0.85, 0.85, 0.82, 1],
    )  # fmt: skip
    spec.worldbody.add_light(name="key", pos=[0.8, -0.6, 1.5], dir=[-0.5, 0.4, -1])
    spec.worldbody.add_camera(
        name="overview", pos=[1.1, -0.5, 0.6], xyaxes=[0.4, 0.9, 0, -0.3, 0.1, 0.9]
    )
    return spec


def build_model(
    design: SpectaDesign | StiffDesign, load: LoadCfg | None = None, cfg: ModelCfg | None = None
) -> mujoco.MjModel:
    """Compiled model of :func:`build_spec` (see there)."""
    return build_spec(design, load, cfg).compile()


def model_text(model: mujoco.MjModel, name: str) -> str | None:
    """The custom text element ``name`` of a model (None if absent)."""
    i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TEXT, name)
    if i < 0:
        return None
    adr, size = int(model.text_adr[i]), int(model.text_size[i])
    return bytes(model.text_data[adr : adr + size]).rstrip(b"\x00").decode()


def load_model_xml(path: str | Path) -> mujoco.MjModel:
    """Compile an MJCF file, turning MuJoCo's parse errors into a one-line ConfigError.

    Raises:
        ConfigError: the file is missing or not valid MJCF (MuJoCo's reason is included).
    """
    p = Path(path)
    if not p.exists():
        raise ConfigError("model", str(p), "an existing MJCF file")
    try:
        return mujoco.MjModel.from_xml_path(str(p))
    except ValueError as e:
        reason = " ".join(str(e).split())
        raise ConfigError("model", str(p), f"valid MJCF ({reason})") from None


def check_names(model: mujoco.MjModel, design: SpectaDesign | StiffDesign, source: str) -> None:
    """Require every joint, equality and actuator the co-simulation addresses.

    Raises:
        ConfigError: names the first missing element and its kind.
    """
    for kind, objtype, name in required_elements(design):
        if mujoco.mj_name2id(model, objtype, name) < 0:
            raise ConfigError(f"{source}: {kind}", name, "a model that defines it (missing)")


def required_elements(design: SpectaDesign | StiffDesign) -> list[tuple[str, int, str]]:
    """(kind, mjtObj, name) of every element the co-simulation needs for ``design``."""
    J, E, A = mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_EQUALITY, mujoco.mjtObj.mjOBJ_ACTUATOR
    if isinstance(design, StiffDesign):
        u = names.STIFF_UNIT
        return [("joint", J, names.motor(u)), ("joint", J, names.LINK),
                ("equality", E, names.gear(u)), ("actuator", A, names.motor(u))]  # fmt: skip
    out: list[tuple[str, int, str]] = []
    for unit in design.ct_units:
        u = unit.name
        out += [("joint", J, j) for j in names.ct_joints(u)]
        out += [("equality", E, names.psi(u)), ("equality", E, names.gamma(u)),
                ("equality", E, names.belt(u))]  # fmt: skip
        out += [("actuator", A, names.motor(u)), ("actuator", A, names.spring(u))]
    c = design.continuous.name
    out += [("joint", J, names.motor(c)), ("joint", J, names.OUTPUT_AXIS), ("joint", J, names.LINK)]
    out += [("equality", E, names.gear(c)), ("equality", E, names.OUTPUT_GEARBOX)]
    out += [("actuator", A, names.motor(c))]
    return out


def joint_dof(model: mujoco.MjModel, name: str) -> int:
    """DOF address of a named hinge joint (raises ConfigError if absent)."""
    j = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
    if j < 0:
        raise ConfigError("joint", name, "a joint of the model")
    return int(model.jnt_dofadr[j])


def element_id(model: mujoco.MjModel, objtype: int, name: str) -> int:
    """Id of a named element (raises ConfigError if absent)."""
    i = mujoco.mj_name2id(model, objtype, name)
    if i < 0:
        raise ConfigError(mujoco.mjtObj(objtype).name[6:].lower(), name, "an element of the model")
    return int(i)


def reference_files() -> dict[str, str]:
    """The checked-in MJCF files (path relative to the repository -> XML text).

    ``models/specta.xml`` is the reference build; the scenes add floor, light and camera:
    ``scenes/specta_pendulum.xml`` (reference build) and ``scenes/stiff_pendulum.xml``
    (RE 50 + GP 62 A on the same pendulum). Regenerate with ``python -m specta_mj.mjcf``.
    """
    from specta_mj.catalog import PENDULUM, REFERENCE_SPECTA, STIFF_REFERENCE

    return {
        "models/specta.xml": build_spec(REFERENCE_SPECTA, PENDULUM).to_xml(),
        "scenes/specta_pendulum.xml": add_scenery(build_spec(REFERENCE_SPECTA, PENDULUM)).to_xml(),
        "scenes/stiff_pendulum.xml": add_scenery(build_spec(STIFF_REFERENCE, PENDULUM)).to_xml(),
    }


if __name__ == "__main__":
    root = Path(__file__).resolve().parent.parent
    for rel, xml in reference_files().items():
        (root / rel).write_text(xml)
        print(f"wrote {rel}")
