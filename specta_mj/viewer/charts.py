"""uPlot charts of torques, currents, electrical power and cumulative energy, with a cursor.

Each chart shows one quantity for every unit against time and a vertical cursor line at the
time being shown. uPlot has no programmatic cursor, so the line is one more series on its
own fixed ``[0, 1]`` scale: two extra samples inserted at the cursor time take the values 0
and 1 (bottom to top of the plot), the samples before it -1 and after it 2, which uPlot
clips away. (NaN gaps are not an option: viser sends float arrays, and uPlot's auto-range
turns NaN into an empty chart.) Series are decimated to at most ``max_points``
samples (min/max per bucket would be better for spiky data; plain striding is our choice,
it keeps the cursor cheap to move).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import viser
import viser.uplot as uplot

from specta_mj.exceptions import ConfigError

UNIT_COLORS = ("#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf")
"""Line colour of unit i (cycled)."""
CURSOR_COLOR = "#444444"


@dataclass(frozen=True, kw_only=True)
class ChartSpec:
    """One chart: a title with unit and a (T, n) array to plot, one line per column."""

    title: str
    values: np.ndarray
    labels: tuple[str, ...] | None = None
    """Legend of the columns; None: the unit names given to :class:`TimeCharts`."""

    def __post_init__(self) -> None:
        if self.labels is not None and len(self.labels) != np.shape(self.values)[1]:
            raise ConfigError(
                f"chart {self.title!r} labels", self.labels, f"{np.shape(self.values)[1]} names"
            )


class TimeCharts:
    """A stack of uPlot charts in the current GUI container sharing one time axis.

    Args:
        server: The viser server.
        time_s: (T,) sample times [s].
        unit_names: Legend labels of the charts whose spec has none (one per column).
        specs: The charts to draw.
        max_points: Upper bound on plotted samples per series (>= 2).
    """

    def __init__(
        self,
        server: viser.ViserServer,
        time_s: np.ndarray,
        unit_names: tuple[str, ...],
        specs: list[ChartSpec],
        max_points: int = 400,
    ) -> None:
        if max_points < 2:
            raise ConfigError("max_points", max_points, "an integer >= 2")
        stride = max(1, int(np.ceil(len(time_s) / max_points)))
        idx = np.unique(np.r_[np.arange(0, len(time_s), stride), len(time_s) - 1])
        self.t = np.asarray(time_s, dtype=float)[idx]
        self.values = [np.asarray(s.values, dtype=float)[idx] for s in specs]
        self.cursor_s = float(self.t[0])
        self.handles = [
            server.gui.add_uplot(
                self._data(k, self.cursor_s),
                _series(spec.labels or unit_names),
                title=spec.title,
                aspect=2.0,
                scales={
                    "x": uplot.Scale(time=False),
                    "cursor": uplot.Scale(auto=False, range=(0.0, 1.0)),
                },
                legend=uplot.Legend(show=True, live=False),
            )
            for k, spec in enumerate(specs)
        ]

    def _data(self, k: int, cursor_s: float) -> tuple[np.ndarray, ...]:
        """Chart k's columns with the two cursor samples inserted at ``cursor_s``."""
        t, v = self.t, self.values[k]
        j = int(np.searchsorted(t, cursor_s))
        row = np.array([np.interp(cursor_s, t, v[:, u]) for u in range(v.shape[1])])
        t2 = np.insert(t, [j, j], cursor_s)
        v2 = np.insert(v, [j, j], row, axis=0)
        cursor = np.full(len(t2), 2.0)
        cursor[:j] = -1.0
        cursor[j : j + 2] = (0.0, 1.0)
        return (t2, *v2.T, cursor)

    def set_cursor(self, t_s: float) -> None:
        """Move every chart's cursor line to time ``t_s`` [s]."""
        self.cursor_s = float(np.clip(t_s, self.t[0], self.t[-1]))
        for k, h in enumerate(self.handles):
            h.data = self._data(k, self.cursor_s)


def _series(labels: tuple[str, ...]) -> tuple[uplot.Series, ...]:
    """Time axis, one coloured line per label, the dashed cursor on its own scale."""
    return (
        uplot.Series(label="t [s]"),
        *(
            uplot.Series(label=n, stroke=UNIT_COLORS[i % len(UNIT_COLORS)], width=1.5)
            for i, n in enumerate(labels)
        ),
        uplot.Series(label="now", stroke=CURSOR_COLOR, width=1.5, dash=[4, 3], scale="cursor"),
    )


def rollout_chart_specs(recording) -> list[ChartSpec]:
    """The charts of a :class:`~.recording.Recording`: per unit torque, current, power and
    cumulative energy (the issue's four), then spring wind and link angle vs reference."""
    link = [recording.link_angle_rad]
    labels = ("link",)
    if recording.link_ref_rad is not None:
        link.append(recording.link_ref_rad)
        labels += ("reference",)
    specs = [
        ChartSpec(title="Motor torque [N m]", values=recording.motor_torque_N_m),
        ChartSpec(title="Motor current [A]", values=recording.current_A),
        ChartSpec(title="Electrical power U I [W]", values=recording.power_W),
        ChartSpec(title="Cumulative electrical energy [J]", values=recording.energy_J),
    ]
    if recording.ct_names:
        specs.append(
            ChartSpec(
                title="Spring wind [turns]",
                values=recording.spring_wind_rad / (2 * np.pi),
                labels=recording.ct_names,
            )
        )
    specs.append(
        ChartSpec(
            title="Link angle [deg]", values=np.degrees(np.stack(link, axis=1)), labels=labels
        )
    )
    return specs


class RollingCharts:
    """uPlot charts of the last ``window`` samples, for live mode (no cursor: now is the end).

    Args:
        server: The viser server.
        unit_names: Legend labels, one per column of each sample.
        titles: One chart per title; :meth:`append` takes one row per chart.
        window: Samples kept (>= 2).
    """

    def __init__(
        self,
        server: viser.ViserServer,
        unit_names: tuple[str, ...],
        titles: tuple[str, ...],
        window: int = 300,
    ) -> None:
        if window < 2:
            raise ConfigError("window", window, "an integer >= 2")
        self.window = window
        self.t: list[float] = []
        self.rows: list[list[np.ndarray]] = [[] for _ in titles]
        n = len(unit_names)
        series = (
            uplot.Series(label="t [s]"),
            *(
                uplot.Series(label=u, stroke=UNIT_COLORS[i % len(UNIT_COLORS)], width=1.5)
                for i, u in enumerate(unit_names)
            ),
        )
        empty = (np.zeros(2), *(np.zeros(2) for _ in range(n)))
        self.handles = [
            server.gui.add_uplot(
                empty,
                series,
                title=title,
                aspect=2.0,
                scales={"x": uplot.Scale(time=False)},
                legend=uplot.Legend(show=True, live=False),
            )
            for title in titles
        ]

    def append(self, t_s: float, values: list[np.ndarray]) -> None:
        """Add one sample (one (n_units,) row per chart) at time ``t_s`` [s] and redraw."""
        self.t.append(float(t_s))
        for rows, v in zip(self.rows, values, strict=True):
            rows.append(np.asarray(v, dtype=float))
        if len(self.t) > self.window:
            del self.t[0]
            for rows in self.rows:
                del rows[0]
        if len(self.t) < 2:
            return
        t = np.array(self.t)
        for h, rows in zip(self.handles, self.rows, strict=True):
            h.data = (t, *np.array(rows).T)

    def clear(self) -> None:
        """Forget every sample (after a reset)."""
        self.t.clear()
        for rows in self.rows:
            rows.clear()
