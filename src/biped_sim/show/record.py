"""Writing a run to rerun (a `.rrd` file or a live viewer): time series on a `sim_time` duration
timeline, sent as columns (one call per series and batch), and a 3-D scene: the robot's geoms as
meshes posed from the recorded `qpos`, the tilted floor, the support polygon, the CoP on the
ground and the load cells as arrows. Styles and the blueprint are static data, sent once.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from biped_sim import arith
from biped_sim.control.walk.gait import Phase
from biped_sim.display import has_display
from biped_sim.errors import DisplayError
from biped_sim.robots import plant_class
from biped_sim.scenario import Scenario
from biped_sim.show.scene import BLUE, GREY, ORANGE, log_geometry
from biped_sim.sim.plant import scene_model
from biped_sim.sim.run import RunResult
from biped_sim.sim.summary import Summary

TIMELINE = "sim_time"
LIVE_HZ = 30.0  # [Hz] what a live viewer is sent
ARROW_M_PER_N = 0.004  # [m/N] load-cell arrow length
LOADED_N = 0.5  # [N] a cell loaded this much is a corner of the support polygon
SUPPORT_HZ = 100.0  # [Hz] the support polygon's rate (its hull is the recorder's costliest part)
EYE_M = (-0.9, -1.2, 0.55)  # [m] the 3-D view's camera, following the tracked body
TRACKED = "/world/robot/torso"
SKIP = {"time", "qpos", "ctrl", "load"}
"""Series not sent as they are: the timeline, the raw coordinates, and the ones sent named."""

NAMES = {
    "cop": ["x", "y"],
    "true_cop": ["x", "y"],
    "cop_in_sole": ["left x", "left y", "right x", "right y"],
    "other_sole": ["left x", "left y", "right x", "right y"],
    "torso": ["along", "across", "up"],
    "clearance": ["left", "right"],
    "on_floor": ["left", "right"],
}


def write_rrd(result: RunResult, path: str | Path, scenario: Scenario) -> None:
    """Write every recorded series of `result` and its 3-D scene to `path`, whole, whatever the
    run's outcome."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    rec = rr.RecordingStream(application_id="biped_sim")
    rec.save(str(path))
    recorder = Recorder(rec, scenario, whole_run=True)
    recorder.send(result.series)
    recorder.finish(result.summary)


def live(scenario: Scenario) -> Recorder:
    """A recorder streaming to a spawned rerun viewer (send it rows at `LIVE_HZ`). The viewer is
    the `rerun` installed beside this Python (the rerun-sdk package's), else the one on PATH."""
    if not has_display(os.environ):
        raise DisplayError(
            "--spawn: no display (DISPLAY and WAYLAND_DISPLAY are unset) for the rerun viewer: "
            "write the run with --rrd FILE and open it with `rerun FILE` where there is one"
        )
    beside = Path(sys.executable).parent / "rerun"
    rec = rr.RecordingStream(application_id="biped_sim")
    try:
        rr.spawn(executable_path=str(beside) if beside.is_file() else None, recording=rec)
    except RuntimeError as e:
        reason = str(e).strip().splitlines()[0]
        raise DisplayError(f"--spawn: cannot start the rerun viewer ({reason})") from None
    return Recorder(rec, scenario)


class Recorder:
    """Sends batches of a run's series to a recording stream; the static scene on creation.

    With `whole_run` the first batch is the whole run, and a component undefined (NaN) in all of
    it is left out, its name too (the sagittal CoP and `p_d_x` in the `square` sagittal mode); a
    live viewer's batches keep every component.
    """

    def __init__(
        self, rec: rr.RecordingStream, scenario: Scenario, whole_run: bool = False
    ) -> None:
        self.rec, self.whole_run = rec, whole_run
        self.model = scene_model(scenario)
        self.data = mujoco.MjData(self.model)
        self.cells = plant_class(scenario.model).cells
        m = self.model
        self.cell_sites = np.array([m.sensor_objid[m.sensor(c).id] for c in self.cells])
        feet = m.site_bodyid[self.cell_sites]
        self.feet = {  # each foot's cells and their positions from the sole's centre
            m.body(b).name: (
                idx,
                m.site_pos[self.cell_sites[idx]] - m.site_pos[self.cell_sites[idx]].mean(0),
            )
            for b in dict.fromkeys(feet)
            for idx in [np.flatnonzero(feet == b)]
        }
        self.bodies = log_geometry(rec, m)
        floor = m.geom("floor").id
        self.floor_pos = m.geom_pos[floor].copy()
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, m.geom_quat[floor])
        self.floor_axes = rot.reshape(3, 3)  # columns: along, across, normal
        self.motors = [m.actuator(i).name for i in range(m.nu)]
        self.limits = m.actuator_ctrlrange[:, 1].copy()
        self.hinges = [
            (m.joint(j).name, int(m.jnt_qposadr[j]))
            for j in range(m.njnt)
            if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE
        ]
        self.phase: int | None = None
        self.views: list[str] = []
        self.kept: dict[str, np.ndarray] = {}  # the components each styled entity is sent

    # --- time series -----------------------------------------------------------------------

    def _scalars(
        self,
        entity: str,
        t: rr.TimeColumn,
        values: np.ndarray,
        names: list[str],
        colors: Any = None,
        view: bool = True,
    ) -> None:
        if entity not in self.kept:  # the first batch: the style, once
            defined = np.isfinite(values).any(axis=0) | (not self.whole_run)
            self.kept[entity] = keep = np.flatnonzero(defined)
            if len(keep):
                if view:
                    self.views.append(entity)
                self.rec.log(
                    entity,
                    rr.SeriesLines(
                        names=[names[i] for i in keep],
                        colors=None if colors is None else [colors[i] for i in keep],
                    ),
                    static=True,
                )
        keep = self.kept[entity]
        if len(keep):
            self.rec.send_columns(
                entity, indexes=[t], columns=rr.Scalars.columns(scalars=values[:, keep])
            )

    def send(self, series: dict[str, np.ndarray]) -> None:
        """Send rows (one per recorded control step) of a run's series."""
        times = series["time"]
        n = len(times)
        if n == 0:
            return
        t = rr.TimeColumn(TIMELINE, duration=times)
        for name, values in series.items():
            if name in SKIP or values.dtype.kind not in "fiub":
                continue
            values = values.astype(float).reshape(n, -1)
            labels = NAMES.get(name, [str(i) for i in range(values.shape[1])])[: values.shape[1]]
            self._scalars(f"series/{name}", t, values, labels if values.shape[1] > 1 else [name])
        load = series["load"]
        self._scalars("series/load", t, load, list(self.cells), _cell_colors(len(self.cells)))
        for foot, (idx, local) in self.feet.items():
            self._scalars(f"cop/{foot}", t, _weighted(load[:, idx], local[:, :2]), ["x", "y"])
        if "ctrl" in series:
            for i, motor in enumerate(self.motors):
                self._scalars(f"torques/{motor}", t, series["ctrl"][:, [i]], [motor], [BLUE])
                if f"torques/{motor}/limit" not in self.kept:  # two rows draw the limits
                    ends = rr.TimeColumn(TIMELINE, duration=[times[0], times[0] + 600.0])
                    limit = np.array([[1.0, -1.0]] * 2) * self.limits[i]
                    self._scalars(
                        f"torques/{motor}/limit",
                        ends,
                        limit,
                        ["+limit", "-limit"],
                        [GREY] * 2,
                        False,
                    )
        if "phase" in series:
            self._phase_text(times, series["phase"])
        if "qpos" in series:
            self._joints(t, series["qpos"])
            self._scene(times, series["qpos"], load)

    def _phase_text(self, times: np.ndarray, phase: np.ndarray) -> None:
        changes = [i for i in range(len(phase)) if (phase[i - 1] if i else self.phase) != phase[i]]
        self.phase = int(phase[-1])
        if changes:
            self.rec.send_columns(
                "phase",
                indexes=[rr.TimeColumn(TIMELINE, duration=times[changes])],
                columns=rr.TextLog.columns(
                    text=[Phase(int(phase[i])).name.lower().replace("_", " ") for i in changes]
                ),
            )

    def _joints(self, t: rr.TimeColumn, qpos: np.ndarray) -> None:
        angles = qpos[:, [adr for _, adr in self.hinges]]
        self._scalars("joints", t, angles, [name for name, _ in self.hinges])
        rolls = [i for i, (name, _) in enumerate(self.hinges) if name.endswith("ankle_roll")]
        if len(rolls) == 2:  # walk/sway.py: phi is the legs' mean lean on their soles
            self._scalars("series/phi", t, angles[:, rolls].mean(axis=1, keepdims=True), ["phi"])

    # --- the 3-D scene ---------------------------------------------------------------------

    def _scene(self, times: np.ndarray, qpos: np.ndarray, load: np.ndarray) -> None:
        t = rr.TimeColumn(TIMELINE, duration=times)
        n = len(qpos)
        m, d = self.model, self.data
        xpos = np.empty((n, m.nbody, 3))
        xquat = np.empty((n, m.nbody, 4))
        cells = np.empty((n, len(self.cells), 3))
        for i, row in enumerate(qpos):
            d.qpos[:] = row
            mujoco.mj_kinematics(m, d)
            xpos[i], xquat[i], cells[i] = d.xpos, d.xquat, d.site_xpos[self.cell_sites]
        for body, path in self.bodies.items():
            self.rec.send_columns(
                path,
                indexes=[t],
                columns=rr.Transform3D.columns(
                    translation=xpos[:, body], quaternion=xquat[:, body][:, [1, 2, 3, 0]]
                ),
            )
        normal = self.floor_axes[:, 2]
        k = len(self.cells)
        self.rec.send_columns(
            "world/load_cells",
            indexes=[t],
            columns=rr.Arrows3D.columns(
                origins=cells.reshape(-1, 3),
                vectors=(load[:, :, None] * ARROW_M_PER_N * normal).reshape(-1, 3),
            ).partition(np.full(n, k)),
        )
        cop = _weighted(load, cells)
        on_ground = np.isfinite(cop[:, 0])
        self.rec.send_columns(
            "world/cop",
            indexes=[t],
            columns=rr.Points3D.columns(positions=self._on_floor(cop[on_ground])).partition(
                on_ground.astype(int)
            ),
        )
        along = arith.times(cop - self.floor_pos, self.floor_axes[:, :2])
        self._scalars("cop/robot", t, along, ["along", "across"])
        rows = _every(times, SUPPORT_HZ)
        floor = self._on_floor(cells[rows].reshape(-1, 3)).reshape(len(rows), -1, 3)
        hulls = [
            support_polygon(p[f > LOADED_N], self.floor_axes) for p, f in zip(floor, load[rows])
        ]
        self.rec.send_columns(
            "world/support_polygon",
            indexes=[rr.TimeColumn(TIMELINE, duration=times[rows])],
            columns=rr.LineStrips3D.columns(strips=[h for h in hulls if len(h)]).partition(
                [int(len(h) > 0) for h in hulls]
            ),
        )

    def _on_floor(self, points: np.ndarray) -> np.ndarray:
        """Project world points onto the floor's surface (1 mm above it, to stay visible)."""
        normal = self.floor_axes[:, 2]
        height = arith.times(points - self.floor_pos, normal)
        return points - (height - 0.001)[:, None] * normal

    # --- end -------------------------------------------------------------------------------

    def finish(self, summary: Summary) -> None:
        """The summary as a text document, the blueprint, and the stream flushed and closed."""
        self.rec.log(
            "summary",
            rr.TextDocument(
                "\n".join(f"{k}: {v}" for k, v in summary.as_dict().items()),
                media_type=rr.MediaType.TEXT,
            ),
            static=True,
        )
        self.rec.send_blueprint(blueprint(self.views))
        self.rec.flush()
        self.rec.disconnect()


def blueprint(series: list[str]) -> rrb.Blueprint:
    """The 3-D view beside the CoP against P_d, the load cells and the phase; every series in a
    second tab."""
    have = set(series)
    cop = [f"/series/{n}" for n in ("cop", "true_cop", "p_d", "p_d_x") if f"series/{n}" in have]
    window = rrb.VisibleTimeRange(  # 3 s either side of the time cursor
        TIMELINE,
        start=rrb.TimeRangeBoundary.cursor_relative(seconds=-3.0),
        end=rrb.TimeRangeBoundary.cursor_relative(seconds=3.0),
    )
    views = [
        ("CoP against P_d [m]", cop),
        ("load cells [N] (left blue, right red)", ["/series/load"]),
    ]
    phases = [f"/series/{n}" for n in ("phase", "support") if f"series/{n}" in have]
    if phases:
        views.append(("phase and true support (0 double, 1 left, 2 right)", phases))
    balance = [
        rrb.TimeSeriesView(
            name=name,
            contents=contents,
            time_ranges=window,
            plot_legend=rrb.PlotLegend(rrb.Corner2D.LeftTop),
        )
        for name, contents in views
    ]
    return rrb.Blueprint(
        rrb.Tabs(
            rrb.Horizontal(
                rrb.Spatial3DView(
                    origin="world",
                    name="robot",
                    eye_controls=rrb.EyeControls3D(
                        position=EYE_M, look_target=(0.0, 0.0, 0.1), tracking_entity=TRACKED
                    ),
                ),
                rrb.Vertical(*balance),
                column_shares=[3, 2],
                name="balance",
            ),
            rrb.Grid(
                *[rrb.TimeSeriesView(origin=f"/{e}", name=e.split("/")[-1]) for e in series],
                name="all series",
            ),
        ),
        collapse_panels=True,
    )


def support_polygon(points: np.ndarray, floor_axes: np.ndarray) -> np.ndarray:
    """The convex hull (Andrew's monotone chain) of points on the floor, closed, in 3-D."""
    if len(points) < 2:
        return points
    uv = arith.times(points, floor_axes[:, :2])
    order = sorted(range(len(points)), key=lambda i: (uv[i, 0], uv[i, 1]))

    def cross(o: int, a: int, b: int) -> float:
        return float(
            (uv[a, 0] - uv[o, 0]) * (uv[b, 1] - uv[o, 1])
            - (uv[a, 1] - uv[o, 1]) * (uv[b, 0] - uv[o, 0])
        )

    def half(indices: list[int]) -> list[int]:
        chain: list[int] = []
        for i in indices:
            while len(chain) >= 2 and cross(chain[-2], chain[-1], i) <= 0.0:
                chain.pop()
            chain.append(i)
        return chain[:-1]

    hull = half(order) + half(order[::-1])
    return points[hull + hull[:1]]


def _every(times: np.ndarray, hz: float) -> np.ndarray:
    """Indices of the rows at about `hz` (with a batch's first row: a live viewer's rows)."""
    if len(times) < 2:
        return np.arange(len(times))
    stride = max(1, round(1.0 / (hz * float(times[1] - times[0]))))
    return np.arange(0, len(times), stride)


def _weighted(load: np.ndarray, points: np.ndarray) -> np.ndarray:
    """The CoP: the load-weighted mean of the cells' points (n, k, d) or (k, d); NaN unloaded."""
    total = load.sum(axis=1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        moment = arith.times(load, points) if points.ndim == 2 else arith.rows_times(load, points)
        cop = moment / total
    cop[total[:, 0] <= LOADED_N] = np.nan
    return cop


def _cell_colors(n: int) -> list[tuple[int, int, int]]:
    """The first foot's cells in blues, the second's in reds."""
    blues = [(31, 119, 180), (70, 150, 210), (110, 180, 230), (150, 205, 245)]
    reds = [(214, 39, 40), (230, 90, 80), (240, 130, 120), (250, 170, 160)]
    return (blues[: n // 2] + reds[: n - n // 2]) if n > 2 else [BLUE, ORANGE][:n]
