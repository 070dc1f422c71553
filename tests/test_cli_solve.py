"""``specta solve`` behaviour around the solver: stdout discipline, files, failures, bad input.

The OCP is replaced by :func:`fixture_solution` (a physically consistent solution built by
inverse dynamics) so these tests check the command itself; the real solver runs end to end
in ``test_cli_solve_e2e.py``.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import specta_mj.ocp as ocp
from specta_mj import catalog
from specta_mj.cli import main
from specta_mj.design_io import load_design
from specta_mj.solution import Solution, load_solution
from specta_mj.stiff import stiff_baseline

try:
    from test_cli_solve_fixture import fixture_solution
except ImportError:  # tests/ as a package
    from tests.test_cli_solve_fixture import fixture_solution


class FakeSolver:
    """Stands in for ``specta_mj.ocp.solve``: records its arguments, chatters on stdout."""

    def __init__(self, result: str = "optimal"):
        self.result = result
        self.calls: list[tuple] = []

    def __call__(self, design, task, options, stiff_design=None):
        self.calls.append((design, task, options, stiff_design))
        os.write(1, b"This is Ipopt version 3.14.x (solver chatter on file descriptor 1)\n")
        os.write(2, b"NLP0012I bonmin chatter on file descriptor 2\n")
        print("casadi-routed solver chatter")  # CasADi prints IPOPT/bonmin via sys.stdout
        sys.stderr.write("solver progress on stderr\n")
        if self.result == "optimal":
            return fixture_solution(design, task, stiff=stiff_design)
        if self.result == "suboptimal":
            sol = fixture_solution(design, task, stiff=stiff_design)
            sol.status, sol.message = "suboptimal", "NLP budget (3) reached: within 0.2 J"
            sol.totals["bound_gap_J"] = 0.2
            return sol
        if self.result == "crash":
            raise RuntimeError("Error in Function::call for 'solver' [IpoptInterface]\nmore")
        if self.result == "nan":
            sol = fixture_solution(design, task, stiff=stiff_design)
            sol.totals["energy_J"] = math.nan
            return sol
        return Solution(
            status=self.result,
            message="torque equality cannot hold at t = 12.0 s",
            design=design,
            task=task,
            options=options.as_dict(),
            solve_time_s=0.5,
            nlp_count=4,
        )


@pytest.fixture
def fake(monkeypatch) -> FakeSolver:
    solver = FakeSolver()
    monkeypatch.setattr(ocp, "solve", solver, raising=False)
    return solver


def test_json_is_the_only_thing_on_stdout(fake, capfd):
    assert main(["solve", "--json"]) == 0
    out, err = capfd.readouterr()
    obj = json.loads(out)  # raises if anything but one JSON object is on stdout
    assert out.count("\n") == 1
    assert obj["status"] == "optimal"
    assert set(obj) >= {"status", "solve_time_s", "specta", "stiff"}
    assert set(obj["specta"]) >= {
        "energy_J", "energy_no_regen_J", "joule_J", "friction_J", "gearing_J",
        "output_gearbox_J", "units",
    }  # fmt: skip
    for unit in obj["specta"]["units"]:
        assert set(unit) >= {"name", "schedule", "energy_J", "joule_J", "friction_J", "gearing_J"}
    assert set(obj["stiff"]) >= {"energy_J", "joule_J", "friction_J", "gearing_J"}
    assert "Ipopt" not in out and "chatter" not in out
    # solver noise is dropped unless --verbose; progress on stderr is kept
    assert "bonmin chatter" not in err and "casadi-routed" not in err
    assert "solver progress on stderr" in err


def test_verbose_sends_solver_output_to_stderr(fake, capfd):
    assert main(["solve", "--json", "--verbose"]) == 0
    out, err = capfd.readouterr()
    json.loads(out)
    assert "This is Ipopt" in err and "bonmin chatter" in err
    assert "casadi-routed solver chatter" in err and "solver progress on stderr" in err


def test_table_on_stdout(fake, capfd):
    assert main(["solve"]) == 0
    out, _ = capfd.readouterr()
    assert "SPECTA total" in out and "stiff" in out and "unit1 (CT)" in out
    assert "Ipopt" not in out


def test_arguments_reach_the_solver(fake, tmp_path):
    rc = main([
        "solve", "--theta-level", "120", "--dtheta", "20", "--mgl", "12", "--hysteresis", "0.1",
        "--units", "unit1", "--n1", "100", "--n2", "4", "--eta-out", "0.8", "--rising-region",
        "--no-recuperation", "--method", "bonmin", "--design", "scenes/reference.toml",
    ])  # fmt: skip
    assert rc == 0
    design, task, opts, stiff = fake.calls[-1]
    # --eta-out is applied to the design, so the solution file carries it
    assert design.output_gearbox.eta == 0.8 and opts.eta_out is None
    ref = load_design("scenes/reference.toml")
    assert (design.ct_units, design.continuous) == (ref.ct_units, ref.continuous)
    assert (task.theta_level_deg, task.dtheta_deg, task.load.MgL) == (120.0, 20.0, 12.0)
    assert (opts.N1, opts.N2, opts.hysteresis, opts.max_nlps) == (100, 4, 0.1, None)
    assert opts.units == ("unit1",)
    assert opts.rising_region and not opts.recuperation and opts.method == "bonmin"
    assert stiff == catalog.STIFF_REFERENCE
    main(["solve", "--units", "none"])
    assert fake.calls[-1][2].units == ()
    main(["solve"])
    assert fake.calls[-1][0] == catalog.REFERENCE_SPECTA
    assert fake.calls[-1][2] == ocp.SolveOptions()


def test_out_file_round_trips(fake, tmp_path, capfd):
    out = tmp_path / "sub" / "sol.json"
    assert main(["solve", "--json", "--out", str(out)]) == 0
    printed = json.loads(capfd.readouterr().out)
    sol = load_solution(out)
    assert sol.ok
    assert sol.totals["energy_J"] == pytest.approx(printed["specta"]["energy_J"], rel=1e-12)
    assert [u.schedule for u in sol.units] == [u["schedule"] for u in printed["specta"]["units"]]
    assert not list(out.parent.glob(".*.tmp"))


def test_stiff_design_option_reaches_the_solver(fake, tmp_path, capfd):
    toml = tmp_path / "stiff.toml"
    toml.write_text('kind = "stiff"\nmotor = "RE50"\ngearbox = { base = "GP62A", eta = 0.8 }\n')
    assert main(["solve", "--json", "--stiff-design", str(toml)]) == 0
    st = json.loads(capfd.readouterr().out)["stiff"]
    assert fake.calls[-1][3] == load_design(toml)
    sol = fixture_solution()
    ref = stiff_baseline(load_design(toml), sol.task.profile(sol.t)).energy
    assert st["energy_J"] == pytest.approx(ref.energy_J, rel=1e-12)
    # A better gearbox than GP 62 A's 70 % loses less in gearing.
    assert st["gearing_J"] < sol.stiff["gearing_J"]


@pytest.mark.parametrize("status", ["infeasible", "failed"])
def test_failed_solve_reports_status_and_keeps_old_file(monkeypatch, tmp_path, capfd, status):
    monkeypatch.setattr(ocp, "solve", FakeSolver(status), raising=False)
    out = tmp_path / "sol.json"
    out.write_text("previous good solution")
    plots = tmp_path / "plots"
    argv = ["solve", "--json", "--out", str(out), "--plot", str(plots)]
    assert main(argv) == 1
    obj = json.loads(capfd.readouterr().out)
    assert obj["status"] == status
    assert obj["reason"] == "torque equality cannot hold at t = 12.0 s"
    assert "specta" not in obj and "stiff" not in obj
    assert out.read_text() == "previous good solution"
    assert not plots.exists()

    assert main(["solve", "--out", str(out)]) == 1
    out_text, err = capfd.readouterr()
    assert out_text == ""
    # the solver's progress lines go to stderr first, the verdict is the last line
    assert err.endswith(
        f"\nspecta: SPECTA solve {status}: torque equality cannot hold at t = 12.0 s\n"
    )


def test_suboptimal_is_a_result_with_its_gap(monkeypatch, tmp_path, capfd):
    monkeypatch.setattr(ocp, "solve", FakeSolver("suboptimal"), raising=False)
    out = tmp_path / "sol.json"
    assert main(["solve", "--json", "--max-nlps", "3", "--out", str(out)]) == 0
    printed, err = capfd.readouterr()
    obj = json.loads(printed)
    assert obj["status"] == "suboptimal" and obj["bound_gap_J"] == 0.2
    assert obj["specta"]["energy_J"] == pytest.approx(load_solution(out).totals["energy_J"])
    assert err.endswith(
        "specta: warning: not proven optimal: NLP budget (3) reached: within 0.2 J\n"
    )
    assert main(["solve", "--max-nlps", "3"]) == 0
    assert "NOT PROVEN OPTIMAL: NLP budget (3) reached" in capfd.readouterr().out


def test_non_finite_result_is_a_failure(monkeypatch, capfd):
    monkeypatch.setattr(ocp, "solve", FakeSolver("nan"), raising=False)
    assert main(["solve", "--json"]) == 1
    obj = json.loads(capfd.readouterr().out)
    assert obj["status"] == "failed" and "non-finite" in obj["reason"]
    assert "specta" not in obj


def test_solver_crash_is_a_failure_not_a_traceback(monkeypatch, capfd):
    monkeypatch.setattr(ocp, "solve", FakeSolver("crash"), raising=False)
    assert main(["solve", "--json"]) == 1
    out, err = capfd.readouterr()
    assert json.loads(out) == {
        "status": "failed",
        "solve_time_s": 0.0,
        "reason": "solver crashed: RuntimeError: Error in Function::call for 'solver' "
        "[IpoptInterface]",
        "nlp_count": 0,
    }
    assert "Traceback" not in err
    assert main(["solve", "--verbose"]) == 1
    assert "Traceback" in capfd.readouterr().err


def _toml(tmp_path: Path, text: str) -> str:
    path = tmp_path / "design.toml"
    path.write_text(text)
    return str(path)


REF = """kind = "specta"
[[ct_units]]
name = "unit1"
motor = "EC60flat"
gearbox = "direct"
spring = "CT0.3"
[continuous]
name = "unit3"
motor = "EC-4pole22"
gearbox = "GP22HP"
"""

BAD_INPUT = [
    (["--theta-level", "200"], "theta_level = 200.0 is invalid: allowed [0, 180] deg"),
    (["--dtheta", "-5"], "dtheta = -5.0 is invalid: allowed [0, 90] deg"),
    (["--mgl", "-1"], "MgL = -1.0 is invalid: allowed a finite number >= 0"),
    (["--units", "unit9"], "--units = 'unit9' is invalid: allowed one of none, unit1, unit2"),
    (["--units", "unit1,unit3"], "--units = 'unit3' is invalid: allowed one of none, unit1, unit2"),
    (["--eta-out", "1.5"], "--eta-out = 1.5 is invalid: allowed (0, 1]"),
    (["--eta-out", "0"], "--eta-out = 0.0 is invalid: allowed (0, 1]"),
    (["--hysteresis", "1.5"], "hysteresis = 1.5 is invalid: allowed [0, 0.99]"),
    (["--n1", "5"], "N1 = 5 is invalid: allowed an integer >= 10"),
    (["--max-nlps", "0"], "max_nlps = 0 is invalid: allowed an integer >= 1 or None"),
    (
        ["--design", "no-such-design"],
        "design = 'no-such-design' is invalid: allowed a readable TOML file or a catalog "
        "design (specta-reference, stiff-reference); No such file or directory",
    ),
    (
        ["--design", "stiff-reference"],
        "--design = 'stiff-reference' is invalid: allowed a design of kind \"specta\" (this one "
        'is "stiff")',
    ),
    (
        ["--stiff-design", "specta-reference"],
        "--stiff-design = 'specta-reference' is invalid: allowed a design of kind \"stiff\" "
        '(this one is "specta")',
    ),
]

BAD_DESIGNS = [
    (
        REF.replace('motor = "EC60flat"', 'motor = "EC99"'),
        "ct_units[0].motor = 'EC99' is invalid: allowed one of EC-4pole22, EC60flat, RE50",
    ),
    (
        REF.replace('gearbox = "direct"', 'gearbox = { base = "GP22HP", n = 0 }'),
        "ct_units[0].gearbox.n = 0 is invalid: allowed a finite number > 0",
    ),
    (
        REF.replace('gearbox = "direct"', 'gearbox = { base = "GP22HP", eta = 1.2 }'),
        "ct_units[0].gearbox.eta = 1.2 is invalid: allowed (0, 1]",
    ),
    (
        REF + "[output_gearbox]\nn = 10.0\neta = 0.0\n",
        "output_gearbox.eta = 0.0 is invalid: allowed (0, 1]",
    ),
    (
        REF.replace('spring = "CT0.3"', 'spring = "CT0.3"\ncolour = "red"'),
        "ct_units[0].colour = 'colour' is invalid: allowed one of belt_ratio, gearbox, motor, "
        "name, spring",
    ),
]


def _bad(argv: list[str], capfd) -> str:
    assert main(["solve", *argv]) == 2
    out, err = capfd.readouterr()
    assert out == ""
    assert err.count("\n") == 1 and "Traceback" not in err
    return err


@pytest.mark.parametrize(("argv", "message"), BAD_INPUT)
def test_bad_input_is_one_line_exit_2(fake, capfd, argv, message):
    assert _bad(argv, capfd) == f"specta: error: {message}\n"
    assert fake.calls == []


@pytest.mark.parametrize(("text", "message"), BAD_DESIGNS)
def test_bad_design_file_is_one_line_exit_2(fake, capfd, tmp_path, text, message):
    assert _bad(["--design", _toml(tmp_path, text)], capfd) == f"specta: error: {message}\n"
    assert fake.calls == []


def test_bad_output_paths_refused_before_solving(fake, capfd, tmp_path):
    err = _bad(["--out", str(tmp_path)], capfd)
    allowed = "allowed a file path (this is a folder)"
    assert err == f"specta: error: --out = {str(tmp_path)!r} is invalid: {allowed}\n"
    afile = tmp_path / "f.png"
    afile.write_text("x")
    err = _bad(["--plot", str(afile)], capfd)
    assert (
        err
        == f"specta: error: --plot = {str(afile)!r} is invalid: allowed a folder (this is a file)\n"
    )
    assert fake.calls == []


def test_unwritable_out_prints_no_result(fake, capfd, tmp_path):
    blocker = tmp_path / "not-a-folder"
    blocker.write_text("x")
    target = blocker / "sol.json"
    assert main(["solve", "--json", "--out", str(target)]) == 2
    out, err = capfd.readouterr()
    assert out == ""  # the file could not be written: no result is printed
    allowed = "allowed a writable file path (File exists)"
    assert err.endswith(f"\nspecta: error: --out = {str(target)!r} is invalid: {allowed}\n")


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            ["--method", "ga"],
            "argument --method: invalid choice: 'ga' (choose from 'bnb', 'bonmin')",
        ),
        (["--theta-level", "abc"], "argument --theta-level: invalid float value: 'abc'"),
        (["--n2", "2.5"], "argument --n2: invalid int value: '2.5'"),
    ],
)
def test_usage_errors_are_one_line_exit_2(capfd, argv, message):
    with pytest.raises(SystemExit) as exc:
        main(["solve", *argv])
    assert exc.value.code == 2
    assert capfd.readouterr().err == f"specta solve: error: {message}\n"


def _specta_exe() -> str:
    exe = shutil.which(
        "specta", path=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"
    )
    assert exe, "the specta console script is not installed (pip install -e .)"
    return exe


def test_real_subprocess_bad_input_one_line_no_traceback():
    proc = subprocess.run(
        [_specta_exe(), "solve", "--theta-level", "200", "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert proc.stderr == "specta: error: theta_level = 200.0 is invalid: allowed [0, 180] deg\n"
