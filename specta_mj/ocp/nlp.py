"""The OCP as one casadi NLP, built once per (design, options); modes are bounded variables.

Decision variables, per CT unit ``i``: motor speed ``w_i``, spring wind ``theta_i`` and
current ``I_i`` at the N1 nodes, and the per-segment mode weights ``cC_i``, ``cD_i``; the
continuous unit's current ``I_q`` at the nodes (its speed is fixed by the task). Fixing a
schedule sets the mode weights' bounds to 0 or 1 (IPOPT removes fixed variables); leaving
them in [0, 1] gives the continuous relaxation used for bounding.

Parameters: interval length ``h``, output-axis speed and required axis torque at the nodes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from specta_mj import physics as ph
from specta_mj.design import SpectaDesign
from specta_mj.ocp.discretization import (
    SpringModel,
    continuous_intervals,
    dot,
    interval_segments,
    mean,
    selection_matrix,
    unit_intervals,
)
from specta_mj.ocp.options import SolveOptions


@dataclass
class Layout:
    """Where each variable lives in the NLP's x vector."""

    N: int
    S: int
    n_ct: int
    offsets: dict = field(default_factory=dict)

    def add(self, name: str, size: int) -> slice:
        start = sum(s.stop - s.start for s in self.offsets.values())
        self.offsets[name] = slice(start, start + size)
        return self.offsets[name]

    @property
    def size(self) -> int:
        return sum(s.stop - s.start for s in self.offsets.values())


def spring_models(design: SpectaDesign, options: SolveOptions) -> list[SpringModel]:
    """The spring model of each CT unit under these options."""
    out = []
    for u in design.ct_units:
        sp = u.spring
        hyst = sp.hysteresis if options.hysteresis is None else options.hysteresis
        lo = 0.0 if options.rising_region else sp.rising_rad
        out.append(SpringModel(hyst, options.rising_region, lo, sp.full_rad))
    return out


@dataclass
class NLPResult:
    """Raw result of one IPOPT solve."""

    x: np.ndarray
    lam_g: np.ndarray
    lam_x: np.ndarray
    objective_J: float
    success: bool
    status: str
    iterations: int


class ScheduleNLP:
    """The discretised OCP for one design and one set of options.

    Args:
        design: The SPECTA build.
        options: Problem options (N1, N2, springs, recuperation, ...).
        ct_units: Indices of the CT units to include (default: all).
        continuous: Include the continuous unit and the axis torque balance. Without it the
            NLP is the stand-alone problem of the included CT units (used by the
            branch and bound, where the units separate).
    """

    def __init__(
        self,
        design: SpectaDesign,
        options: SolveOptions,
        ct_units: list[int] | None = None,
        continuous: bool = True,
    ):
        self.design = design
        self.options = options
        self.ct = list(range(len(design.ct_units))) if ct_units is None else list(ct_units)
        self.continuous = continuous
        N, S = options.N1, options.N2
        self.seg = interval_segments(N, S)
        self.M = selection_matrix(self.seg, S)
        self.springs = spring_models(design, options)
        L = self.layout = Layout(N, S, len(self.ct))
        for i in self.ct:
            L.add(f"w{i}", N)
            L.add(f"th{i}", N)
            L.add(f"I{i}", N - 1)
        for i in self.ct:
            L.add(f"cC{i}", S)
            L.add(f"cD{i}", S)
        if not options.recuperation:
            for i in self.ct:
                L.add(f"p{i}", N - 1)
            if continuous:
                L.add("pq", N - 1)

        x = ca.SX.sym("x", L.size)
        p = ca.SX.sym("p", 1 + 2 * N)
        h, w_axis, T_axis = p[0], p[1 : 1 + N], p[1 + N : 1 + 2 * N]
        w_axis_bar, T_axis_bar = mean(w_axis), mean(T_axis)
        eps_W, eps_r = options.eps_power_W, options.eps_rate_rad_s
        self.n_params = 1 + 2 * N

        g, lbg, ubg = [], [], []

        def add(expr, lo, hi):
            g.append(expr)
            n = expr.shape[0]
            lbg.append(np.broadcast_to(lo, n))
            ubg.append(np.broadcast_to(hi, n))

        def voltage_bounds(motor, I, w_nodes):
            for w_end in (w_nodes[:-1], w_nodes[1:]):
                add(ph.motor_voltage(motor, I, w_end), -motor.U_max, motor.U_max)

        powers = {}
        T_connected = 0
        for i in self.ct:
            u = design.ct_units[i]
            cC = dot(self.M, x[L.offsets[f"cC{i}"]])
            cD = dot(self.M, x[L.offsets[f"cD{i}"]])
            w, th, I = (x[L.offsets[f"{k}{i}"]] for k in ("w", "th", "I"))
            q = unit_intervals(u, self.springs[i], h, w_axis_bar, w, th, I, cC, cD, eps_W, eps_r)
            add(q["kinematics"], 0.0, 0.0)
            add(q["motor"], 0.0, 0.0)
            voltage_bounds(u.motor, I, w)
            add(x[L.offsets[f"cC{i}"]] + x[L.offsets[f"cD{i}"]], 0.0, 1.0)
            powers[f"{i}"] = q["power_W"]
            T_connected = T_connected + cD * q["T"]
        if continuous:
            cq = design.continuous
            T_q = T_axis_bar - T_connected
            qc = continuous_intervals(cq, h, w_axis, T_q, None, eps_W)
            add(qc["I"], -cq.motor.I_nom, cq.motor.I_nom)
            voltage_bounds(cq.motor, qc["I"], cq.gearbox.n * w_axis)
            if np.isfinite(cq.gearbox.T_max):
                add(T_q, -cq.gearbox.T_max, cq.gearbox.T_max)
            powers["q"] = qc["power_W"]

        if options.recuperation:
            objective = h * sum(ca.sum1(P) for P in powers.values())
        else:
            objective = 0
            for key, P in powers.items():
                slack = x[L.offsets[f"p{key}"]]
                add(slack - P, 0.0, np.inf)
                objective = objective + h * ca.sum1(slack)

        self.lbg = np.concatenate(lbg) if lbg else np.zeros(0)
        self.ubg = np.concatenate(ubg) if ubg else np.zeros(0)
        nlp = {"x": x, "p": p, "f": objective, "g": ca.vertcat(*g)}
        self.nlp = nlp
        opts = {
            "ipopt.print_level": 0,
            "ipopt.sb": "yes",
            "print_time": False,
            "ipopt.tol": options.tol,
            "ipopt.max_iter": 1000,
            "ipopt.mu_strategy": "adaptive",
        }
        self.solver = ca.nlpsol("specta_ocp", "ipopt", nlp, opts)
        self._g = ca.Function("g", [x, p], [nlp["g"]])
        self._base_bounds()

    def violation(self, x: np.ndarray, params: np.ndarray, lbx, ubx) -> float:
        """Largest violation of the constraints and bounds at ``x``."""
        g = np.asarray(self._g(x, params)).ravel()
        return float(
            max(
                np.max(np.maximum(self.lbg - g, 0.0), initial=0.0),
                np.max(np.maximum(g - self.ubg, 0.0), initial=0.0),
                np.max(np.maximum(lbx - x, 0.0), initial=0.0),
                np.max(np.maximum(x - ubx, 0.0), initial=0.0),
            )
        )

    # -- bounds ---------------------------------------------------------------------------

    def _base_bounds(self) -> None:
        L = self.layout
        lbx = np.full(L.size, -np.inf)
        ubx = np.full(L.size, np.inf)
        for i in self.ct:
            u = self.design.ct_units[i]
            sw, sth, sI = (L.offsets[f"{k}{i}"] for k in ("w", "th", "I"))
            lbx[sw], ubx[sw] = -u.motor.w_max, u.motor.w_max
            lbx[sw.start] = ubx[sw.start] = 0.0  # motors at rest at start and end
            lbx[sw.stop - 1] = ubx[sw.stop - 1] = 0.0
            sp = self.springs[i]
            lbx[sth], ubx[sth] = sp.wind_min_rad, sp.wind_max_rad
            lbx[sth.start] = ubx[sth.start] = sp.wind_min_rad  # start and end uncharged
            lbx[sth.stop - 1] = ubx[sth.stop - 1] = sp.wind_min_rad
            lbx[sI], ubx[sI] = -u.motor.I_nom, u.motor.I_nom
            for k in ("cC", "cD"):
                s = L.offsets[f"{k}{i}"]
                lbx[s], ubx[s] = 0.0, 1.0
        for key, s in L.offsets.items():
            if key.startswith("p"):
                lbx[s], ubx[s] = 0.0, np.inf
        self.lbx0, self.ubx0 = lbx, ubx

    def mode_bounds(self, lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Variable bounds for mode-weight boxes.

        Args:
            lo, hi: (n_ct, N2, 2) lower and upper bounds of (cC, cD) per CT unit of the design
                and segment (units not in this NLP are ignored).
        """
        lbx, ubx = self.lbx0.copy(), self.ubx0.copy()
        L = self.layout
        for i in self.ct:
            for j, k in enumerate(("cC", "cD")):
                s = L.offsets[f"{k}{i}"]
                lbx[s], ubx[s] = lo[i, :, j], hi[i, :, j]
        return lbx, ubx

    # -- solve ----------------------------------------------------------------------------

    def initial_guess(self, params: np.ndarray) -> np.ndarray:
        """A start point: motors at rest, springs uncharged."""
        x0 = np.zeros(self.layout.size)
        for i in self.ct:
            x0[self.layout.offsets[f"th{i}"]] = self.springs[i].wind_min_rad
        return x0

    def solve(
        self,
        params: np.ndarray,
        lbx: np.ndarray,
        ubx: np.ndarray,
        x0: np.ndarray | None = None,
        lam_g0: np.ndarray | None = None,
        lam_x0: np.ndarray | None = None,
    ) -> NLPResult:
        """Solve with the given bounds (from :meth:`mode_bounds`)."""
        if x0 is None:
            x0 = self.initial_guess(params)
        x0 = np.clip(x0, lbx, ubx)
        args = dict(x0=x0, p=params, lbx=lbx, ubx=ubx, lbg=self.lbg, ubg=self.ubg)
        if lam_g0 is not None:
            args["lam_g0"] = lam_g0
        if lam_x0 is not None:
            args["lam_x0"] = lam_x0
        sol = self.solver(**args)
        stats = self.solver.stats()
        return NLPResult(
            x=np.asarray(sol["x"]).ravel(),
            lam_g=np.asarray(sol["lam_g"]).ravel(),
            lam_x=np.asarray(sol["lam_x"]).ravel(),
            objective_J=float(sol["f"]),
            success=bool(stats.get("success", False)),
            status=str(stats.get("return_status", "unknown")),
            iterations=int(stats.get("iter_count", -1)),
        )

    def split(self, x: np.ndarray) -> dict[str, np.ndarray]:
        """The named pieces of a solution vector."""
        return {k: x[s] for k, s in self.layout.offsets.items()}
