"""Energy-optimal SPECTA control for one task: the schedule search, the final joint NLP, the
stiff baseline, packed into a :class:`~specta_mj.solution.Solution`."""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from specta_mj.design import SpectaDesign
from specta_mj.exceptions import ConfigError, UnknownNameError
from specta_mj.ocp.bnb import MAX_CT_UNITS, SearchResult, branch_and_bound, continuous_table
from specta_mj.ocp.discretization import segment_edges
from specta_mj.ocp.ledger import evaluate
from specta_mj.ocp.limits import check_task
from specta_mj.ocp.nlp import ScheduleNLP
from specta_mj.ocp.options import SolveOptions
from specta_mj.ocp.params import output_eta, task_params
from specta_mj.ocp.schedules import unit_schedules
from specta_mj.solution import Solution
from specta_mj.stiff import stiff_baseline
from specta_mj.task import TaskCfg


def mode_box(schedules: list[str], n_ct: int, n_segments: int) -> np.ndarray:
    """(n_ct, N2, 2) 0/1 values of (cC, cD) for fixed schedules."""
    box = np.zeros((n_ct, n_segments, 2))
    for i, s in enumerate(schedules):
        for j, c in enumerate(s):
            box[i, j, 0] = c == "C"
            box[i, j, 1] = c == "D"
    return box


class OcpSolver:
    """The OCP for one design and options; build once, solve many tasks.

    Raises:
        UnknownNameError: ``options.units`` names a unit the design does not have.
        ConfigError: the design has more CT units than the search handles.
    """

    def __init__(self, design: SpectaDesign, options: SolveOptions | None = None):
        options = options or SolveOptions()
        if not isinstance(design, SpectaDesign):
            raise ConfigError("design", getattr(design, "name", design), "a SPECTA design")
        names = [u.name for u in design.ct_units]
        for n in options.units or ():
            if n not in names:
                raise UnknownNameError("units", n, names)
        if len(design.ct_units) > MAX_CT_UNITS and options.method == "bnb":
            raise ConfigError(
                "ct_units (count)", len(design.ct_units),
                f"<= {MAX_CT_UNITS} for method bnb (use method bonmin)",
            )  # fmt: skip
        if options.eta_out is not None:
            # carried by the design, so the solution file (and its rollout) has it
            design = replace(
                design, output_gearbox=replace(design.output_gearbox, eta=options.eta_out)
            )
        self.design, self.options = design, options
        self.recruitable = [options.units is None or n in options.units for n in names]
        self.joint = ScheduleNLP(design, options)
        self._unit_nlps: dict[int, ScheduleNLP] = {}

    def unit_nlp(self, i: int) -> ScheduleNLP:
        """Stand-alone NLP of CT unit ``i`` (built on first use)."""
        if i not in self._unit_nlps:
            self._unit_nlps[i] = ScheduleNLP(self.design, self.options, [i], continuous=False)
        return self._unit_nlps[i]

    # -- search ---------------------------------------------------------------------------

    def _search(self, params, profile) -> SearchResult:
        opt, n_ct = self.options, len(self.design.ct_units)
        nlp = self.joint
        h = float(params[0])
        spaces = [
            unit_schedules(
                u,
                nlp.springs[i],
                profile.theta,
                nlp.seg,
                opt.N2,
                self.design.output_gearbox.n,
                h,
                self.recruitable[i],
            )  # fmt: skip
            for i, u in enumerate(self.design.ct_units)
        ]
        table = continuous_table(self.design, opt, nlp.springs, params, nlp.seg)
        infos = {(i, info.schedule): info for i, sp in enumerate(spaces) for info in sp}
        memo: dict = {}

        def solve_unit(i: int, schedule: str):
            if "C" not in schedule:  # motor never coupled: it rests, no current, no energy
                return 0.0, None, ""
            key = (i, infos[(i, schedule)].problem_key())
            if key not in memo:
                un = self.unit_nlp(i)
                scheds = [schedule if k == i else "L" * opt.N2 for k in range(n_ct)]
                box = mode_box(scheds, n_ct, opt.N2)
                r = un.solve(params, *un.mode_bounds(box, box))
                self._nlp_solves += 1
                if not r.success:
                    memo[key] = (np.inf, None, r.status if "Infeasible" not in r.status else "")
                else:
                    memo[key] = (r.objective_J, r, "")
            return memo[key]

        def out_of_budget() -> bool:
            return opt.max_nlps is not None and self._nlp_solves >= opt.max_nlps

        return branch_and_bound(
            table, spaces, solve_unit, gap_J=opt.gap_J, out_of_budget=out_of_budget
        )

    def _assemble(self, result: SearchResult, params, schedules: list[str]) -> np.ndarray:
        """Joint solution vector from the units' own solutions (exact: the problem separates).

        A unit without charging segments rests; its wind follows the connected segments.
        """
        nlp, opt = self.joint, self.options
        N = opt.N1
        h, w_axis = float(params[0]), params[1 : 1 + N]
        w_axis_bar = 0.5 * (w_axis[1:] + w_axis[:-1])
        x = nlp.initial_guess(params)
        box = mode_box(schedules, len(self.design.ct_units), opt.N2)
        for i in range(len(self.design.ct_units)):
            x[nlp.layout.offsets[f"cC{i}"]] = box[i, :, 0]
            x[nlp.layout.offsets[f"cD{i}"]] = box[i, :, 1]
            r = result.unit_solutions.get(i)
            if r is None:
                cD = nlp.M @ box[i, :, 1]
                th0 = nlp.springs[i].wind_min_rad
                x[nlp.layout.offsets[f"th{i}"]] = th0 + np.concatenate(
                    [[0.0], np.cumsum(-h * cD * w_axis_bar)]
                )
                continue
            un = self.unit_nlp(i)
            for key in (f"w{i}", f"th{i}", f"I{i}", f"p{i}"):
                if key in un.layout.offsets and key in nlp.layout.offsets:
                    x[nlp.layout.offsets[key]] = r.x[un.layout.offsets[key]]
        return x

    # -- public ---------------------------------------------------------------------------

    def solve(self, task: TaskCfg) -> Solution:
        """Energy-optimal currents and lock schedule for ``task``.

        Never raises for a solver failure: the Solution's ``status`` is ``"infeasible"`` or
        ``"failed"`` with the reason in ``message``.

        Raises:
            TaskBeyondLimitsError: the task is beyond the design's data-sheet limits.
        """
        t_start = time.perf_counter()
        opt, design = self.options, self.design
        n_ct = len(design.ct_units)
        params, profile, _, _ = task_params(design, task, opt.N1, opt.eta_out)
        hyst = max([s.hysteresis for s in self.joint.springs], default=0.0)
        check_task(design, task, profile, output_eta(design, opt.eta_out), hyst)
        stiff = self._stiff(task, profile)
        base = dict(design=design, task=task, options=opt.as_dict(), stiff=stiff)

        if opt.method == "bonmin":
            from specta_mj.ocp.minlp import solve_minlp

            schedules, nlp_count, note = solve_minlp(self.joint, params, self.recruitable)
            result = None
            if schedules is None:
                return self._fail("infeasible" if "nfeasible" in note else "failed", note,
                                  base, t_start, nlp_count)  # fmt: skip
            x0 = None
        else:
            self._nlp_solves = 0
            result = self._search(params, profile)
            nlp_count = self._nlp_solves
            if not result.schedules:
                return self._fail(
                    "infeasible",
                    "no lock schedule satisfies the bounds (current, voltage, torque, wind)",
                    base, t_start, nlp_count,
                )  # fmt: skip
            schedules = result.schedules
            x0 = self._assemble(result, params, schedules)

        # The joint fixed-schedule NLP: needed for bonmin's schedule and with a rising region
        # (the units do not separate exactly); on request a polish from the assembled unit
        # solutions, kept when it finds a better local optimum (the smoothed NLP is mildly
        # non-convex).
        x = x0
        if x0 is None or opt.rising_region or opt.polish:
            box = mode_box(schedules, n_ct, opt.N2)
            lbx, ubx = self.joint.mode_bounds(box, box)
            r = self.joint.solve(params, lbx, ubx, x0=x0)
            nlp_count += 1
            if r.success and (x0 is None or opt.rising_region or r.objective_J < result.energy_J):
                x = r.x
            elif x0 is None or self.joint.violation(x0, params, lbx, ubx) > 1e-6:
                return self._fail(
                    "failed", f"final NLP: IPOPT {r.status}", base, t_start, nlp_count
                )
        units, og, totals = evaluate(self.joint, x, params, profile, schedules)
        status = "optimal"
        message = "optimal schedule by branch and bound" if opt.method == "bnb" else "bonmin"
        if result is not None:
            totals["bound_gap_J"] = max(result.gap_J, 0.0) if not result.proven else 0.0
            if not result.proven:
                status = "suboptimal"
                message = (
                    f"NLP budget ({opt.max_nlps}) reached: best schedule found is within "
                    f"{result.gap_J:.3g} J of the lower bound"
                )
        if result is not None and result.failures:
            # a unit NLP that neither converged nor proved infeasibility is skipped as if
            # infeasible: say so, the optimum is then only over the schedules that solved
            message += (
                f"; {len(result.failures)} unit NLP(s) did not converge and were skipped "
                f"(first: {result.failures[0]})"
            )
        if opt.method == "bnb" and opt.rising_region:
            message += (
                "; rising region: connected springs' torque depends on the wind, the search's "
                "separation is approximate there"
            )
        return Solution(
            status=status,
            message=message,
            t=profile.t,
            segment_edges_s=segment_edges(profile.t, self.joint.seg),
            link={
                "theta_rad": profile.theta,
                "omega_rad_s": profile.omega,
                "alpha_rad_s2": profile.alpha,
                "torque_N_m": profile.torque,
            },
            units=units,
            output_gearbox=og,
            totals=totals,
            solve_time_s=time.perf_counter() - t_start,
            nlp_count=nlp_count,
            **base,
        )

    def _stiff(self, task: TaskCfg, profile) -> dict:
        from specta_mj.catalog import STIFF_REFERENCE

        res = stiff_baseline(self.stiff_design or STIFF_REFERENCE, profile)
        d = res.energy.as_dict()
        d["violations"] = list(res.violations)
        return d

    stiff_design = None
    """The stiff design to compare with (None: the catalog's STIFF_REFERENCE)."""

    @staticmethod
    def _fail(status, message, base, t_start, nlp_count) -> Solution:
        return Solution(
            status=status,
            message=message,
            solve_time_s=time.perf_counter() - t_start,
            nlp_count=nlp_count,
            **base,
        )


_CACHE: dict = {}


def solve(
    design: SpectaDesign,
    task: TaskCfg,
    options: SolveOptions | None = None,
    stiff_design=None,
) -> Solution:
    """Solve the OCP for one task (reuses a built solver per design and options)."""
    options = options or SolveOptions()
    key = (design, options)
    if key not in _CACHE:
        if len(_CACHE) > 8:
            _CACHE.clear()
        _CACHE[key] = OcpSolver(design, options)
    solver = _CACHE[key]
    solver.stiff_design = stiff_design
    return solver.solve(task)
