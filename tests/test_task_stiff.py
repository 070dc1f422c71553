"""The task profile (spec 3.1) and the stiff baseline."""

import math

import numpy as np
import pytest

from specta_mj import catalog
from specta_mj.exceptions import ConfigError
from specta_mj.stiff import stiff_baseline
from specta_mj.task import TaskCfg, TaskProfile


def test_profile_is_c2_at_rest_at_both_ends_and_hits_its_levels():
    task = TaskCfg(theta_level_deg=70, dtheta_deg=10)
    t = np.linspace(0, 50, 200001)
    p = task.profile(t)
    dt = t[1] - t[0]
    np.testing.assert_allclose(np.gradient(p.theta, dt), p.omega, atol=1e-6)
    np.testing.assert_allclose(np.gradient(p.omega, dt), p.alpha, atol=1e-4)
    assert np.max(np.abs(np.diff(p.alpha))) < 1e-3  # continuous acceleration
    for arr in (p.theta, p.omega, p.alpha):
        assert abs(arr[0]) < 1e-12 and abs(arr[-1]) < 1e-12
    assert math.degrees(p.theta.max()) == pytest.approx(80.0, abs=1e-3)
    assert math.degrees(task.profile(np.array([15.0, 35.0])).theta[0]) == pytest.approx(70.0)
    ld = task.load
    np.testing.assert_allclose(
        p.torque, ld.J_out * p.alpha + ld.nu_out * p.omega + ld.MgL * np.sin(p.theta)
    )


@pytest.mark.parametrize(
    ("kw", "message"),
    [
        ({"theta_level_deg": 190}, "theta_level = 190 is invalid: allowed [0, 180] deg"),
        ({"dtheta_deg": -5}, "dtheta = -5 is invalid: allowed [0, 90] deg"),
        ({"freq_hz": 0}, "freq_hz = 0 is invalid"),
    ],
)
def test_task_validation(kw, message):
    with pytest.raises(ConfigError) as e:
        TaskCfg(**kw)
    assert str(e.value).startswith(message)


def test_stiff_static_hold_equals_closed_form():
    d = catalog.STIFF_REFERENCE
    th = math.radians(70)
    MgL = 15.0
    t = np.linspace(0, 10, 101)
    z = np.zeros_like(t)
    prof = TaskProfile(t=t, theta=z + th, omega=z, alpha=z, torque=z + MgL * math.sin(th))
    r = stiff_baseline(d, prof)
    m, g = d.motor, d.gearbox
    I = MgL * math.sin(th) / (g.n * g.eta * m.k_t)  # zero power: C = eta (module convention)
    assert r.energy.energy_J == pytest.approx(m.R * I**2 * 10.0, rel=1e-12)
    assert r.energy.joule_J == pytest.approx(r.energy.energy_J)
    assert r.energy.gearing_J == 0.0 and r.energy.friction_J == 0.0


def test_stiff_ledger_closes_and_converges():
    task = TaskCfg(theta_level_deg=120, dtheta_deg=20)
    energies = []
    for n in (250, 1000, 4000):
        e = stiff_baseline(catalog.STIFF_REFERENCE, task.profile(task.grid(n))).energy
        parts = e.joule_J + e.friction_J + e.gearing_J + e.kinetic_J + e.delivered_J
        assert e.energy_J == pytest.approx(parts, rel=1e-12)
        assert e.energy_no_regen_J >= e.energy_J
        energies.append(e.energy_J)
    assert abs(energies[0] - energies[2]) / energies[2] < 0.01
    assert abs(energies[1] - energies[2]) / energies[2] < 0.002
