"""Writing a run to a rerun recording (.rrd): time series on a `sim_time` timeline, sent as
columns in one call per series, the series' styles and the blueprint as static data."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from biped_sim.run import RunResult

SKIP = {"time", "qpos", "skeleton"}
"""Series not sent as scalars: the timeline itself and the raw generalised coordinates."""

NAMES = {"cop": ["x", "y"], "torso": ["along", "across", "up"], "clearance": ["left", "right"]}
MAIN_VIEWS = (
    ("CoP against P_d [m]", ("cop", "p_d")),
    ("load cells [N]", ("load",)),
    ("phase (0 double, 1 left, 2 right, 3 fallen)", ("phase",)),
    ("body angle [rad]", ("theta",)),
)


def write_rrd(result: RunResult, path: str | Path) -> None:
    """Write every recorded series of `result` to `path`, whole, whatever the run's outcome."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    rec = rr.RecordingStream(application_id="biped_sim")
    rec.save(str(path))
    t = result.series["time"]
    time_column = rr.TimeColumn("sim_time", duration=t)
    views: list[rrb.View] = []
    spatial: list[rrb.View] = []
    for name, values in result.series.items():
        if name in SKIP or values.dtype.kind not in "fiub":
            continue
        values = values.astype(float).reshape(len(t), -1)
        entity = f"series/{name}"
        labels = NAMES.get(name, [str(i) for i in range(values.shape[1])])[: values.shape[1]]
        rec.log(
            entity, rr.SeriesLines(names=labels if values.shape[1] > 1 else [name]), static=True
        )
        rec.send_columns(entity, indexes=[time_column], columns=rr.Scalars.columns(scalars=values))
        views.append(rrb.TimeSeriesView(origin=entity, name=name))
    if "torso" in result.series:
        torso = result.series["torso"]
        rec.log("world/torso_path", rr.LineStrips3D([torso]), static=True)
        rec.send_columns(
            "world/torso",
            indexes=[time_column],
            columns=rr.Points3D.columns(positions=torso).partition(np.ones(len(t), dtype=int)),
        )
        if "skeleton" in result.series:
            sk = result.series["skeleton"]  # (n, 6, 3): each leg hip -> ankle -> sole, and the hips
            strips = np.stack(
                [sk[:, [0, 1, 2]], sk[:, [3, 4, 5]], sk[:, [0, 3, 3]]], axis=1
            ).reshape(-1, 3, 3)
            rec.send_columns(
                "world/robot",
                indexes=[time_column],
                columns=rr.LineStrips3D.columns(strips=strips).partition(np.full(len(t), 3)),
            )
        spatial.append(rrb.Spatial3DView(origin="world", name="robot (floor frame)"))
    rec.log(
        "summary",
        rr.TextDocument(
            "\n".join(f"{k}: {v}" for k, v in result.summary.items()), media_type=rr.MediaType.TEXT
        ),
        static=True,
    )
    main = [
        rrb.TimeSeriesView(
            name=label, contents=[f"/series/{n}" for n in names if n in result.series]
        )
        for label, names in MAIN_VIEWS
    ]
    main = [
        v
        for v, (_, names) in zip(main, MAIN_VIEWS, strict=True)
        if any(n in result.series for n in names)
    ]
    rec.send_blueprint(
        rrb.Blueprint(
            rrb.Tabs(
                rrb.Grid(*views[:1], *main, name="balance"), rrb.Grid(*views, name="all series")
            )
        )
    )
    rec.flush()
    rec.disconnect()
