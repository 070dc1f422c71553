"""PNG figures of a solution: what is drawn is the solution's data, files are valid PNGs."""

from __future__ import annotations

import numpy as np
import pytest

from specta_mj.exceptions import ConfigError
from specta_mj.solution import MODE_LOCKS, Solution
from specta_mj.solution_plots import (
    FIGURES,
    interval_locks,
    lock_states_figure,
    losses_figure,
    spring_axis_torque,
    write_solution_plots,
)
from specta_mj.table import solve_summary

try:
    from test_cli_solve_fixture import fixture_solution
except ImportError:  # tests/ as a package
    from tests.test_cli_solve_fixture import fixture_solution

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def sol() -> Solution:
    return fixture_solution()


def test_writes_every_figure_as_png(sol, tmp_path):
    paths = write_solution_plots(sol, tmp_path / "plots")
    assert [p.name for p in paths] == [f"{name}.png" for name in FIGURES]
    for p in paths:
        data = p.read_bytes()
        assert data.startswith(PNG_MAGIC) and len(data) > 5_000
    assert not list((tmp_path / "plots").glob(".*.tmp"))


def test_refuses_a_failed_solution(sol, tmp_path):
    failed = Solution(status="failed", message="x", design=sol.design, task=sol.task, options={})
    with pytest.raises(ConfigError, match="solution.status = 'failed' is invalid"):
        write_solution_plots(failed, tmp_path)
    assert not any(tmp_path.iterdir())


def test_lock_traces_follow_the_schedule():
    sol = fixture_solution()
    sol.units[0].schedule = "CDDLLDDC"
    fig = lock_states_figure(sol)
    ax = fig.axes[0]
    edges = sol.segment_edges_s
    mids = 0.5 * (edges[1:] + edges[:-1])
    lines = ax.get_lines()
    assert [ln.get_label() for ln in lines] == ["psi", "lambda", "gamma"]
    for j, line in enumerate(lines):
        x, y = line.get_xdata(), line.get_ydata()
        # where="post": the value at the last edge <= t holds until the next edge
        drawn = y[np.searchsorted(x, mids, side="right") - 1] - 1.5 * (2 - j)
        expect = [MODE_LOCKS[c][j] for c in "CDDLLDDC"]
        np.testing.assert_array_equal(drawn, expect)
    letters = [t.get_text() for t in ax.texts]
    assert "".join(letters) == "CDDLLDDC"


def test_every_interval_has_an_allowed_lock_state(sol):
    locks = interval_locks(sol, "LCDLCDLC")
    assert locks.shape == (len(sol.t) - 1, 3)
    psi, lam, gam = locks.T
    # spec section 1: the ratchet never blocks an engaged clutch, no motor-to-output path,
    # no free-running spring.
    assert np.all((1 - lam) * psi == 0) and np.all((1 - lam) * gam == 0)
    assert np.all(psi * lam * gam == 0) and np.all((1 - gam) * (1 - psi) * lam == 0)
    # 8 equal segments of 50 s: interval at t = 7 s lies in segment 2 (C)
    k = np.searchsorted(sol.t, 7.0) - 1
    assert tuple(locks[k]) == MODE_LOCKS["C"]


def test_spring_on_axis_only_when_connected():
    sol = fixture_solution()
    sol.units[0].schedule = "DDDDLLLL"
    T = spring_axis_torque(sol, sol.units[0])
    mid = 0.5 * (sol.t[1:] + sol.t[:-1])
    T_spring = sol.design.ct_units[0].spring.T_spring
    np.testing.assert_allclose(T[mid < 25.0], T_spring)
    np.testing.assert_allclose(T[mid > 25.0], 0.0)


def test_loss_bars_are_the_summary(sol):
    s = solve_summary(sol)
    ax = losses_figure(sol).axes[0]
    bars = {c.get_label(): [r.get_height() for r in c.patches] for c in ax.containers}
    stiff = s["stiff"]
    np.testing.assert_allclose(
        bars["stiff"],
        [stiff["joule_J"], stiff["friction_J"], stiff["gearing_J"], stiff["energy_J"]],
    )
    stacked = np.sum([bars[f"SPECTA {u['name']}"] for u in s["specta"]["units"]], axis=0)
    stacked += np.array(bars["SPECTA output gearbox"])
    sp = s["specta"]
    np.testing.assert_allclose(stacked, [sp["joule_J"], sp["friction_J"], sp["gearing_J"]])
    np.testing.assert_allclose(bars["SPECTA total"], [sp["energy_J"]])
