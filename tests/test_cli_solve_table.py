"""The summary (``--json`` object) and text table of a solution: sums, balance, failures."""

from __future__ import annotations

import math

import numpy as np
import pytest

from specta_mj import catalog
from specta_mj.solution import Solution
from specta_mj.stiff import stiff_baseline
from specta_mj.table import format_table, solve_summary

try:
    from test_cli_solve_fixture import fixture_solution
except ImportError:  # tests/ as a package
    from tests.test_cli_solve_fixture import fixture_solution


@pytest.fixture(scope="module")
def sol() -> Solution:
    return fixture_solution()


def test_summary_energy_balance_counts_output_gearbox_once(sol):
    """E = Joule + friction + gearing (units + output gearbox) + kinetic + link work + stored."""
    sp = solve_summary(sol)["specta"]
    tot = sol.totals
    rhs = (
        sp["joule_J"]
        + sp["friction_J"]
        + sp["gearing_J"]
        + tot["kinetic_J"]
        + tot["link_work_J"]
        + tot["spring_stored_J"]
    )
    assert sp["energy_J"] == pytest.approx(rhs, rel=1e-9)
    assert sp["output_gearbox_J"] > 0
    unit_gearing = sum(u.energy["gearing_J"] for u in sol.units)
    assert sp["gearing_J"] == pytest.approx(unit_gearing + sp["output_gearbox_J"], rel=1e-12)


def test_summary_units_sum_to_total(sol):
    sp = solve_summary(sol)["specta"]
    assert [u["name"] for u in sp["units"]] == catalog.REFERENCE_SPECTA.unit_names
    assert sum(u["energy_J"] for u in sp["units"]) == pytest.approx(sp["energy_J"], rel=1e-12)
    assert sum(u["joule_J"] for u in sp["units"]) == pytest.approx(sp["joule_J"], rel=1e-12)
    # Clamping recuperation can only raise the energy.
    assert sp["energy_no_regen_J"] >= sp["energy_J"]


def test_summary_stiff_is_the_inverse_dynamics_ledger(sol):
    st = solve_summary(sol)["stiff"]
    ref = stiff_baseline(catalog.STIFF_REFERENCE, sol.task.profile(sol.t)).energy
    assert st["energy_J"] == pytest.approx(ref.energy_J, rel=1e-12)
    assert st["joule_J"] + st["friction_J"] + st["gearing_J"] == pytest.approx(
        ref.losses_J, rel=1e-12
    )
    keys = {"energy_J", "energy_no_regen_J", "joule_J", "friction_J", "gearing_J", "violations"}
    assert set(st) == keys
    assert st["violations"] == []  # RE 50 + GP 62 A handles (70, 10, 15) within its data sheet


def test_table_rows_match_summary(sol):
    text = format_table(sol)
    sp = solve_summary(sol)["specta"]
    rows = {line.split("  ")[0].strip(): line for line in text.splitlines()}
    total = [float(x) for x in rows["SPECTA total"].split()[2:6]]
    expect = [sp["energy_J"], sp["joule_J"], sp["friction_J"], sp["gearing_J"]]
    np.testing.assert_allclose(total, expect, atol=5e-4)
    unit1 = rows["unit1 (CT)"].split()
    assert unit1[-1] == "D" * sol.options["N2"]
    assert rows["unit2 (CT)"].split()[-1] == "L" * sol.options["N2"]
    gain = float(rows["gain (stiff - SPECTA)"].split()[4])
    assert gain == pytest.approx(solve_summary(sol)["stiff"]["energy_J"] - sp["energy_J"], abs=1e-3)


def test_failed_solution_shows_no_numbers(sol):
    failed = Solution(
        status="infeasible",
        message="torque equality cannot hold at t = 12.0 s",
        design=sol.design,
        task=sol.task,
        options={},
        solve_time_s=1.5,
        nlp_count=3,
    )
    s = solve_summary(failed)
    assert s == {
        "status": "infeasible",
        "solve_time_s": 1.5,
        "reason": "torque equality cannot hold at t = 12.0 s",
        "nlp_count": 3,
    }
    text = format_table(failed)
    assert text == "SPECTA solve infeasible: torque equality cannot hold at t = 12.0 s"
    assert "\n" not in text


def test_summary_is_finite_json_numbers(sol):
    s = solve_summary(sol)
    numbers = [v for v in s["specta"].values() if isinstance(v, float)]
    numbers += [v for u in s["specta"]["units"] for v in u.values() if isinstance(v, float)]
    assert all(math.isfinite(x) for x in numbers)
