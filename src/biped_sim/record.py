"""Writing a run to a rerun recording (.rrd): time series on a `sim_time` timeline, sent as
columns in one call per series, the series' styles and the blueprint as static data."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from biped_sim.run import RunResult

SKIP = {"time", "qpos"}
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
        spatial.append(rrb.Spatial3DView(origin="world", name="torso (floor frame)"))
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
