"""Value lists, --set paths and grid expansion: counts, order, keys, one-line errors."""

import pytest

from specta_mj.exceptions import ConfigError
from specta_mj.study.grid import parse_set, parse_values
from specta_mj.study.plan import SweepCfg, expand


def test_ranges_are_inclusive_and_free_of_float_drift():
    assert parse_values("--theta-level", "0:170:10") == tuple(range(0, 171, 10))
    assert len(parse_values("--dtheta", "0:30:5")) == 7
    eta = parse_values("--set eta", "0.59:0.9:0.05")
    assert eta == (0.59, 0.64, 0.69, 0.74, 0.79, 0.84, 0.89)
    assert parse_values("--mgl", "10,15,20") == (10, 15, 20)
    assert parse_values("x", "0.1:0.3:0.1") == (0.1, 0.2, 0.3)


def test_lists_keep_names_when_not_numeric():
    assert parse_values("m", "EC60flat,EC-4pole22", numeric=False) == ("EC60flat", "EC-4pole22")
    assert parse_set("unit1.motor=EC60flat,EC-4pole22") == (
        "unit1.motor",
        ("EC60flat", "EC-4pole22"),
    )


@pytest.mark.parametrize("text", ["0:170", "0:170:0", "10:0:5", "a:b:c", "1,,2", "", "1:2:3:4"])
def test_malformed_range_names_field_and_text(text):
    with pytest.raises(ConfigError) as e:
        parse_values("--theta-level", text)
    msg = str(e.value)
    assert msg.startswith(f"--theta-level = {text!r} is invalid: allowed START:STOP:STEP")
    assert "\n" not in msg


def test_malformed_set_names_it():
    with pytest.raises(ConfigError, match=r"^--set = 'unit2.gearbox.eta' is invalid: allowed PATH"):
        parse_set("unit2.gearbox.eta")


def test_expand_counts_groups_and_keys():
    cfg = SweepCfg(
        theta_level_deg=parse_values("t", "0:170:10"),
        dtheta_deg=parse_values("d", "0:30:5"),
        hysteresis=(0.0, 0.1),
        options={"N1": 50},
    )
    pts = expand(cfg)
    assert len(pts) == 252
    assert len({p.key for p in pts}) == 252
    # grouped by hysteresis so a worker keeps one solver for long runs of points
    hs = [p.coords["hysteresis"] for p in pts]
    assert hs == sorted(hs)
    # keys depend on the inputs only: the same config gives the same keys
    assert [p.key for p in expand(cfg)] == [p.key for p in pts]
    assert pts[0].options == {"N1": 50, "hysteresis": 0.0}


def test_set_overrides_design_and_appears_as_coordinate():
    cfg = SweepCfg(overrides=(("unit2.gearbox.eta", (0.59, 0.7)),))
    pts = expand(cfg)
    assert [p.coords["unit2.gearbox.eta"] for p in pts] == [0.59, 0.7]
    assert [p.design.ct_units[1].gearbox.eta for p in pts] == [0.59, 0.7]
    assert pts[0].key != pts[1].key


def test_unknown_path_is_named():
    with pytest.raises(ConfigError) as e:
        expand(SweepCfg(overrides=(("unit9.gearbox.eta", (0.7,)),)))
    msg = str(e.value)
    assert msg.startswith("--set unit9.gearbox.eta = 'unit9' is invalid")
    assert "unit1" in msg and "unit2" in msg


def test_bad_values_are_refused_before_any_work():
    with pytest.raises(ConfigError, match=r"^--set unit2.gearbox.eta = 1.2 is invalid: allowed"):
        expand(SweepCfg(overrides=(("unit2.gearbox.eta", (0.7, 1.2)),)))
    with pytest.raises(ConfigError, match=r"^theta_level = 190 is invalid: allowed \[0, 180\] deg"):
        expand(SweepCfg(theta_level_deg=(170, 190)))
    with pytest.raises(ConfigError, match=r"^--mgl = -5 is invalid"):
        expand(SweepCfg(MgL=(-5,)))
    with pytest.raises(ConfigError, match=r"^hysteresis = 2.0 is invalid"):
        expand(SweepCfg(hysteresis=(2.0,)))
    with pytest.raises(ConfigError, match=r"^--design = 'stiff-reference' is invalid"):
        expand(SweepCfg(designs=("stiff-reference",)))


def test_joined_paths_move_together():
    path = "unit2.gearbox.eta+unit3.gearbox.eta"
    pts = expand(SweepCfg(overrides=(parse_set(f"{path}=0.59,0.8"),)))
    assert [(p.design.ct_units[1].gearbox.eta, p.design.continuous.gearbox.eta) for p in pts] == [
        (0.59, 0.59),
        (0.8, 0.8),
    ]
    assert [p.coords[path] for p in pts] == [0.59, 0.8]
