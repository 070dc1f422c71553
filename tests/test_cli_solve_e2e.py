"""``specta solve`` end to end with the real OCP at the reference working point (70, 10, 15)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from specta_mj import catalog
from specta_mj.cli import main
from specta_mj.solution import load_solution
from specta_mj.solution_plots import FIGURES
from specta_mj.stiff import stiff_baseline


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """One real solve of the reference point: (printed JSON, solution file, plot folder)."""
    folder = tmp_path_factory.mktemp("solve")
    out, plots = folder / "reference.json", folder / "plots"
    capture = folder / "stdout.txt"
    # The command writes to the real file descriptor 1 as well as sys.stdout; capture both
    # by running it on a file.
    with open(capture, "w") as f:
        saved_fd, saved_py = os.dup(1), sys.stdout
        os.dup2(f.fileno(), 1)
        sys.stdout = f
        try:
            rc = main(["solve", "--json", "--out", str(out), "--plot", str(plots)])
        finally:
            sys.stdout.flush()
            os.dup2(saved_fd, 1)
            os.close(saved_fd)
            sys.stdout = saved_py
    assert rc == 0
    return json.loads(capture.read_text()), load_solution(out), plots


def test_reference_point_is_optimal_and_balanced(reference):
    printed, sol, _ = reference
    assert printed["status"] == sol.status == "optimal"
    sp = printed["specta"]
    assert sp["energy_J"] == pytest.approx(sol.totals["energy_J"], rel=1e-12)
    # electrical = losses + mechanical work + stored, to 1e-6 of the energy turnover
    turnover = sp["joule_J"] + sp["friction_J"] + sp["gearing_J"] + abs(sp["energy_J"])
    assert abs(sol.totals["balance_residual_J"]) <= 1e-6 * turnover
    for unit in sp["units"]:
        kind = sol.unit(unit["name"]).kind
        if kind == "ct":
            assert len(unit["schedule"]) == sol.options["N2"]
            assert set(unit["schedule"]) <= set("LCD")
        assert min(unit["joule_J"], unit["friction_J"], unit["gearing_J"]) >= -1e-9
    assert sp["energy_no_regen_J"] >= sp["energy_J"] - 1e-9


def test_reference_stiff_is_the_inverse_dynamics(reference):
    printed, sol, _ = reference
    ref = stiff_baseline(catalog.STIFF_REFERENCE, sol.task.profile(sol.t)).energy
    assert printed["stiff"]["energy_J"] == pytest.approx(ref.energy_J, rel=1e-6)
    assert printed["stiff"]["joule_J"] == pytest.approx(ref.joule_J, rel=1e-6)


def test_reference_bounds_hold_in_the_file(reference):
    _, sol, _ = reference
    for u in sol.units:
        cfg = (
            sol.design.continuous
            if u.kind == "continuous"
            else next(c for c in sol.design.ct_units if c.name == u.name)
        )
        m = cfg.motor
        assert np.max(np.abs(u.current_A)) <= m.I_nom * (1 + 1e-6)
        assert np.max(np.abs(u.voltage_V)) <= m.U_max * (1 + 1e-6)
        assert np.max(np.abs(u.motor_speed_rad_s)) <= m.w_max * (1 + 1e-6)
        if u.spring_wind_rad is not None:
            assert np.min(u.spring_wind_rad) >= -1e-6
            assert np.max(u.spring_wind_rad) <= cfg.spring.full_rad * (1 + 1e-6)
            # back to its start wind: nothing borrowed from a pre-charged spring
            assert u.spring_wind_rad[-1] == pytest.approx(u.spring_wind_rad[0], abs=1e-6)


def test_reference_plots_written(reference):
    _, _, plots = reference
    assert sorted(p.name for p in plots.iterdir()) == sorted(f"{n}.png" for n in FIGURES)


def _specta_exe() -> str:
    bindir = Path(sys.executable).parent
    exe = shutil.which("specta", path=f"{bindir}{os.pathsep}{os.environ['PATH']}")
    assert exe, "the specta console script is not installed (pip install -e .)"
    return exe


def test_task_beyond_motor_limits_is_one_line_exit_2():
    """MgL 60 N m at 90 deg asks for more than 41 N m the reference build can give."""
    proc = subprocess.run(
        [_specta_exe(), "solve", "--theta-level", "90", "--dtheta", "0", "--mgl", "60", "--json"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 2, proc.stderr
    assert proc.stdout == ""
    assert proc.stderr.startswith("specta: error: MgL = 60")
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr


def test_reference_table_shows_the_same_figures(reference, capfd):
    printed, _, _ = reference
    assert main(["solve"]) == 0
    out = capfd.readouterr().out
    rows = {line.split("  ")[0].strip(): line.split() for line in out.splitlines() if line}
    total = [float(x) for x in rows["SPECTA total"][2:6]]
    sp = printed["specta"]
    expect = [sp["energy_J"], sp["joule_J"], sp["friction_J"], sp["gearing_J"]]
    assert total == pytest.approx(expect, abs=1e-3)
    stiff = [float(x) for x in rows["stiff"][1:5]]
    st = printed["stiff"]
    assert stiff == pytest.approx(
        [st[k] for k in ("energy_J", "joule_J", "friction_J", "gearing_J")], abs=1e-3
    )
    for unit in sp["units"]:
        if unit["schedule"]:
            assert rows[f"{unit['name']} (CT)"][-1] == unit["schedule"]
