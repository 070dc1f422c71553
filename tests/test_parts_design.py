"""Parts, catalog, design files and overrides: validation names the field and the range."""

import dataclasses
from pathlib import Path

import pytest

from specta_mj import catalog
from specta_mj.design_io import design_from_dict, load_design, with_override
from specta_mj.exceptions import ConfigError, UnknownNameError
from specta_mj.parts import GearboxCfg, MotorCfg

SCENES = Path(__file__).resolve().parents[1] / "scenes"


def test_reference_toml_is_the_catalog_reference_build():
    assert load_design(SCENES / "reference.toml") == catalog.REFERENCE_SPECTA
    assert load_design(SCENES / "stiff.toml") == catalog.STIFF_REFERENCE
    assert load_design("specta-reference") == catalog.REFERENCE_SPECTA


def test_spec_section4_torque_figures():
    d = catalog.REFERENCE_SPECTA
    g = d.continuous.gearbox
    axis = sum(u.spring.T_spring for u in d.ct_units) + g.T_max
    assert axis == pytest.approx(4.1)
    assert axis * d.output_gearbox.n == pytest.approx(41.0)
    stiff = catalog.STIFF_REFERENCE
    assert stiff.motor.T_nom * stiff.gearbox.n * stiff.gearbox.eta == pytest.approx(39.4, abs=0.1)


@pytest.mark.parametrize(
    ("path", "value", "message"),
    [
        ("unit2.gearbox.eta", 1.2, "unit2.gearbox.eta = 1.2 is invalid: allowed (0, 1]"),
        ("unit2.gearbox.eta", 0.0, "unit2.gearbox.eta = 0.0 is invalid: allowed (0, 1]"),
        ("unit3.gearbox.n", -3.0, "unit3.gearbox.n = -3.0 is invalid: allowed a finite number > 0"),
        ("output_gearbox.eta", 1.5, "output_gearbox.eta = 1.5 is invalid: allowed (0, 1]"),
    ],
)
def test_bad_override_values_name_field_value_and_range(path, value, message):
    with pytest.raises(ConfigError) as e:
        with_override(catalog.REFERENCE_SPECTA, path, value)
    assert str(e.value) == message


def test_unknown_part_and_key_are_named():
    with pytest.raises(UnknownNameError, match=r"ct_units\[0\].motor = 'EC99'.*EC60flat"):
        design_from_dict(
            {"ct_units": [{"name": "u", "motor": "EC99", "spring": "CT0.3"}],
             "continuous": {"name": "c", "motor": "RE50"}}
        )  # fmt: skip
    with pytest.raises(UnknownNameError, match="continuous.gear = 'gear'"):
        design_from_dict({"continuous": {"name": "c", "motor": "RE50", "gear": "x"}})
    with pytest.raises(UnknownNameError, match="unit9"):
        with_override(catalog.REFERENCE_SPECTA, "unit9.gearbox.eta", 0.7)


def test_toml_errors(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("kind = 'specta'\n[continuous\n")
    with pytest.raises(ConfigError, match="valid TOML"):
        load_design(bad)
    with pytest.raises(ConfigError, match="a readable TOML file"):
        load_design(tmp_path / "missing.toml")
    part = tmp_path / "eta.toml"
    part.write_text(
        'name = "x"\n[[ct_units]]\nname = "u1"\nmotor = "EC60flat"\nspring = "CT0.3"\n'
        '[continuous]\nname = "u3"\nmotor = "EC-4pole22"\n'
        'gearbox = { base = "GP22HP", eta = 0.7 }\n'
    )
    d = load_design(part)
    assert d.continuous.gearbox.eta == 0.7 and d.continuous.gearbox.n == 109.0


def test_part_validation():
    with pytest.raises(ConfigError, match="eta = 1.1"):
        GearboxCfg(name="g", n=10, eta=1.1)
    with pytest.raises(ConfigError, match="k_t = -1"):
        dataclasses.replace(catalog.RE50, k_t=-1)
    assert isinstance(catalog.motor("RE50"), MotorCfg)
    with pytest.raises(UnknownNameError, match="motor = 'nope'"):
        catalog.motor("nope")


def test_override_changes_fingerprint():
    d2 = with_override(catalog.REFERENCE_SPECTA, "unit2.gearbox.eta", 0.7)
    assert d2.fingerprint() != catalog.REFERENCE_SPECTA.fingerprint()
    assert (
        with_override(catalog.REFERENCE_SPECTA, "unit1.motor", "EC-4pole22").ct_units[0].motor
        == catalog.EC4POLE22
    )


def test_get_value_reads_dotted_paths():
    from specta_mj.design_io import get_value

    ref = catalog.REFERENCE_SPECTA
    assert get_value(ref, "unit2.gearbox.eta") == 0.59
    assert get_value(ref, "unit1.motor") == "EC60flat"
    assert get_value(ref, "output_gearbox.n") == 10.0
    with pytest.raises(UnknownNameError, match="unit9"):
        get_value(ref, "unit9.gearbox.eta")
