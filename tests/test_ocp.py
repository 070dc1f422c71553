"""Energy-optimal control: balance, bounds, optimality of the schedule search, convergence."""

import itertools
import json

import numpy as np
import pytest

from specta_mj import catalog
from specta_mj.design_io import with_override
from specta_mj.exceptions import SolutionFormatError, TaskBeyondLimitsError, UnknownNameError
from specta_mj.ocp import OcpSolver, SolveOptions, solve
from specta_mj.ocp.params import task_params
from specta_mj.ocp.solver import mode_box
from specta_mj.parts import LoadCfg
from specta_mj.solution import load_solution, save_solution
from specta_mj.task import TaskCfg

REF = catalog.REFERENCE_SPECTA
T70 = TaskCfg(theta_level_deg=70, dtheta_deg=10)
T120 = TaskCfg(theta_level_deg=120, dtheta_deg=20)


@pytest.fixture(scope="module")
def solutions():
    out = {}
    for name, opts, task in [
        ("70", SolveOptions(), T70),
        ("120", SolveOptions(), T120),
        ("120-hyst", SolveOptions(hysteresis=0.1), T120),
        ("70-noregen", SolveOptions(recuperation=False), T70),
        ("90-unit1", SolveOptions(units=("unit1",)), TaskCfg(theta_level_deg=90, dtheta_deg=5)),
    ]:
        out[name] = solve(REF, task, opts)
    return out


def test_every_solution_is_optimal_and_its_ledger_closes(solutions):
    for name, sol in solutions.items():
        assert sol.status == "optimal", name
        tot = sol.totals
        through = sum(abs(u.energy["energy_J"]) for u in sol.units) + tot["joule_J"]
        parts = (
            tot["joule_J"] + tot["friction_J"] + tot["gearing_J"] + tot["output_gearbox_J"]
            + tot["hysteresis_J"] + tot["kinetic_J"] + tot["spring_stored_J"] + tot["link_work_J"]
        )  # fmt: skip
        assert abs(tot["energy_J"] - parts) <= 1e-6 * through, name
        for u in sol.units:  # per unit: electrical = losses + kinetic + delivered
            e = u.energy
            rest = e["joule_J"] + e["friction_J"] + e["gearing_J"] + e["kinetic_J"]
            assert e["energy_J"] == pytest.approx(rest + e["delivered_J"], abs=1e-6 * through)
        assert tot["energy_no_regen_J"] >= tot["energy_J"] - 1e-9


def test_all_bounds_hold(solutions):
    for name, sol in solutions.items():
        d = sol.design
        motors = [u.motor for u in d.ct_units] + [d.continuous.motor]
        for u, m in zip(sol.units, motors, strict=True):
            w = u.motor_speed_rad_s
            assert np.all(np.abs(u.current_A) <= m.I_nom + 1e-6), (name, u.name)
            assert np.all(np.abs(w) <= m.w_max + 1e-6)
            for w_end in (w[:-1], w[1:]):
                assert np.all(np.abs(m.R * u.current_A + m.k_t * w_end) <= m.U_max + 1e-6)
        assert np.all(np.abs(sol.units[-1].torque_N_m) <= d.continuous.gearbox.T_max + 1e-6)
        for u, cfg in zip(sol.units[:-1], d.ct_units, strict=True):
            th = u.spring_wind_rad
            lo = cfg.spring.rising_rad  # flat region only by default
            assert th.min() >= lo - 1e-6 and th.max() <= cfg.spring.full_rad + 1e-6
            assert th[0] == pytest.approx(lo) and th[-1] == pytest.approx(lo, abs=1e-6)
            assert u.motor_speed_rad_s[0] == 0 and u.motor_speed_rad_s[-1] == 0


def test_wind_follows_the_lock_schedule(solutions):
    sol = solutions["70"]
    d = sol.design
    edges = sol.segment_edges_s
    theta = sol.link["theta_rad"]
    for u in sol.units[:-1]:
        for j, mode in enumerate(u.schedule):
            k = np.flatnonzero((sol.t >= edges[j] - 1e-9) & (sol.t <= edges[j + 1] + 1e-9))
            dw = u.spring_wind_rad[k] - u.spring_wind_rad[k[0]]
            if mode == "L":
                np.testing.assert_allclose(dw, 0, atol=1e-7)
            if mode == "D":  # belt 1:1, output gearbox n_out: wind falls as the link rises
                w = sol.link["omega_rad_s"][k]
                dq = np.concatenate([[0], np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(sol.t[k]))])
                np.testing.assert_allclose(dw, -d.output_gearbox.n * dq, atol=1e-6)  # the scheme
                exact = theta[k] - theta[k[0]]
                # trapezoidal error at h = 0.2 s where the oscillation fades in: a few 0.01 rad
                np.testing.assert_allclose(dw, -d.output_gearbox.n * exact, atol=0.05)
    # the ratchet holds a locked spring without current: a locked unit uses no energy
    for u in sol.units[:-1]:
        if set(u.schedule) == {"L"}:
            assert u.energy["energy_J"] == 0.0


def test_recuperation_clamp_and_restricted_units(solutions):
    assert solutions["70-noregen"].totals["energy_J"] >= solutions["70"].totals["energy_J"] - 1e-6
    s = solutions["90-unit1"]
    assert set(s.units[1].schedule) == {"L"}  # unit2 may not be recruited


def test_branch_and_bound_matches_exhaustive_enumeration():
    """Every feasible schedule of unit 2 solved as a joint NLP: the search picks the best."""
    opts = SolveOptions(N1=60, N2=4, units=("unit2",))
    solver = OcpSolver(REF, opts)
    for task in (T70, T120):
        sol = solver.solve(task)
        params, *_ = task_params(REF, task, opts.N1, None)
        nlp = solver.joint
        best = (np.inf, None)
        for letters in itertools.product("LCD", repeat=opts.N2):
            sched = ["LLLL", "".join(letters)]
            box = mode_box(sched, 2, opts.N2)
            r = nlp.solve(params, *nlp.mode_bounds(box, box))
            if r.success and r.objective_J < best[0]:
                best = (r.objective_J, sched[1])
        # equal up to the gap and the NLPs' local optimality (~0.05 % seen)
        assert sol.totals["energy_J"] <= best[0] * (1 + 1e-3) + 2 * opts.gap_J, (task, best)
        assert sol.units[1].schedule == best[1] or sol.totals["energy_J"] <= best[0] + 1e-3


def test_units_separate_exactly_for_flat_springs(solutions):
    """The joint NLP on the found schedule gives the energy the separable search assembled."""
    for key, task, opts in (
        ("70", T70, SolveOptions()),
        ("120-hyst", T120, SolveOptions(hysteresis=0.1)),
    ):
        sol = solutions[key]
        solver = OcpSolver(REF, opts)
        params, *_ = task_params(REF, task, opts.N1, None)
        box = mode_box([u.schedule for u in sol.units[:-1]], 2, opts.N2)
        r = solver.joint.solve(params, *solver.joint.mode_bounds(box, box))
        assert r.success
        # equal up to the NLP's local optimality (the smoothed problem is mildly non-convex)
        assert r.objective_J == pytest.approx(sol.totals["energy_J"], rel=2e-3)


@pytest.mark.slow
def test_bonmin_agrees_with_the_search_on_two_working_points():
    for task in (T70, T120):
        a = solve(REF, task, SolveOptions(N1=60, N2=4))
        b = solve(REF, task, SolveOptions(N1=60, N2=4, method="bonmin"))
        assert a.status == b.status == "optimal"
        assert [u.schedule for u in a.units] == [u.schedule for u in b.units]
        assert a.totals["energy_J"] == pytest.approx(b.totals["energy_J"], rel=2e-3)


@pytest.mark.slow
def test_energy_converges_in_N1():
    for task in (T70, T120):
        coarse = solve(REF, task, SolveOptions(N1=250))
        fine = solve(REF, task, SolveOptions(N1=1000))
        assert fine.status == "optimal"
        rel = abs(coarse.totals["energy_J"] - fine.totals["energy_J"]) / fine.totals["energy_J"]
        assert rel < 0.01, rel


def test_bad_input_is_named():
    with pytest.raises(TaskBeyondLimitsError, match=r"MgL = 80 N m is beyond .*\(allowed MgL <="):
        solve(REF, TaskCfg(theta_level_deg=90, dtheta_deg=0, load=LoadCfg(MgL=80.0)))
    with pytest.raises(UnknownNameError, match="units = 'unit7'"):
        OcpSolver(REF, SolveOptions(units=("unit7",)))


def test_infeasible_schedule_space_reports_status_not_numbers():
    # the continuous unit alone cannot hold 70 deg, and no spring may be recruited
    weak = with_override(REF, "unit3.gearbox.T_max", 1.2)
    sol = solve(weak, T70, SolveOptions(units=()))
    assert sol.status == "infeasible"
    assert "no lock schedule" in sol.message
    assert sol.totals == {} and sol.units == []


def test_solution_file_round_trip_and_refusals(tmp_path, solutions):
    sol = solutions["70"]
    path = tmp_path / "s.json"
    save_solution(sol, path)
    back = load_solution(path)
    assert back.design == sol.design and back.task == sol.task
    np.testing.assert_array_equal(back.units[1].current_A, sol.units[1].current_A)
    assert [u.schedule for u in back.units] == [u.schedule for u in sol.units]
    d = json.loads(path.read_text())
    d["format_version"] = 99
    path.write_text(json.dumps(d))
    with pytest.raises(SolutionFormatError, match="format_version = 99"):
        load_solution(path)
    d["format_version"] = 1
    d["design"]["ct_units"][0]["motor"]["R"] = 1.0
    path.write_text(json.dumps(d))
    with pytest.raises(SolutionFormatError, match="design_fingerprint"):
        load_solution(path)
    path.write_text("{not json")
    with pytest.raises(SolutionFormatError, match="not valid JSON"):
        load_solution(path)


def test_nlp_budget_reports_suboptimal_with_its_gap():
    task = TaskCfg(theta_level_deg=170, dtheta_deg=0)  # a static hold: many near-ties
    sol = solve(REF, task, SolveOptions(max_nlps=3))
    assert sol.status == "suboptimal"
    assert "NLP budget (3) reached" in sol.message
    assert sol.totals["bound_gap_J"] > 0
    assert sol.nlp_count <= 3 + 2  # the budget, the NLP in flight and the final polish
