"""What a video or the viewer draws over the robot: the true CoP (from the cells' true loads, as
the judge sees it) and the controller's `P_d` on the floor, each load cell's true load as an
arrow, and the controller's phase as a caption. It reads recorded series (a video) or the live
state and the controller's probes (the viewer); the controller reads nothing of it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import NamedTuple

import mujoco
import numpy as np

from biped_sim.errors import ConfigError
from biped_sim.robots.biped import SIDES

ARROW_M_PER_N = 0.006  # [m/N] a load cell's arrow
ARROW_MAX_N = 30.0  # [N] longer loads (the landing's spikes) are drawn at this length
LIFT_M = 0.010  # [m] the markers' height over the floor, just above the soles' 8 mm
COP_RADIUS_M = 0.015
LINE_M = 0.003  # [m] the P_d line's and the arrows' width
P_D_HALF_M = 0.08  # [m] half the P_d line: the sole's half-length
SOLE_SITES = tuple(f"{side}_sole" for side in SIDES)  # P_d's frames, by `p_d_sole`
COLOURS = {  # RGB, 0-255
    "cop": (255, 127, 14),
    "p_d": (44, 200, 44),
    "loads": (255, 230, 40),
}
LABELS = {"cop": "true CoP", "p_d": "P_d (controller)", "loads": "cell loads"}
SHAPES = {"cop": "orange disc", "p_d": "green line", "loads": "yellow arrows"}
PHASES = ("double support", "single support on the left foot", "single support on the right foot")
FEET = ("both feet down", "left foot down", "right foot down", "no foot down")  # `metrics.support`


@dataclass(frozen=True)
class Overlay:
    """Which marks to draw: `--overlay cop,p_d,loads,phase` (the default, all), or `none`."""

    cop: bool = True
    p_d: bool = True
    loads: bool = True
    phase: bool = True

    @classmethod
    def from_flag(cls, text: str) -> Overlay:
        """From `--overlay`'s comma-separated names, `all` or `none`; a ConfigError otherwise."""
        names = [f.name for f in fields(cls)]
        if text in ("all", "none"):
            return cls(*[text == "all"] * len(names))
        chosen = [n.strip() for n in text.split(",")]
        unknown = [n for n in chosen if n not in names]
        if unknown or not text:
            raise ConfigError(
                "--overlay", None, f"expected some of {','.join(names)}, all or none (got {text!r})"
            )
        return cls(**{n: n in chosen for n in names})

    @property
    def marks(self) -> tuple[str, ...]:
        """The marks drawn in the scene, in the legend's order."""
        return tuple(n for n in COLOURS if getattr(self, n))


EVERY_MARK = Overlay()
"""The default: every mark drawn."""


class Marks(NamedTuple):
    """One instant's inputs: the cells' true loads [N], `P_d` [m] (lateral, NaN: none) in sole
    `p_d_sole`'s frame with its sagittal part `p_d_x` (NaN: none), the controller's phase
    (0 double, 1 left, 2 right; -1: none) and the true support (`metrics.support`; -1: none)."""

    loads: np.ndarray
    p_d: float = math.nan
    p_d_sole: int = 0
    p_d_x: float = math.nan
    phase: int = -1
    support: int = -1


def true_loads(series: dict[str, np.ndarray], cells: tuple[str, ...]) -> np.ndarray:
    """(n, cells) [N] the cells' true loads, before noise, fault and filter."""
    if "load_raw" in series:
        return series["load_raw"]
    return np.stack([series[c] for c in cells], axis=1)  # the two-link model's F_H, F_T


def marks_at(series: dict[str, np.ndarray], loads: np.ndarray, row: int) -> Marks:
    """Row `row`'s marks from a run's recorded series."""

    def value(name: str, default: float) -> float:
        return float(series[name][row]) if name in series else default

    return Marks(
        loads[row],
        value("p_d", math.nan),
        int(value("p_d_sole", 0)),
        value("p_d_x", math.nan),
        int(value("phase", -1)),
        int(value("support", -1)),
    )


def viewer_texts(painter: Painter, marks: Marks, has_p_d: bool) -> tuple[str, str]:
    """The viewer's overlay text in two columns: the phase, then each mark's name and shape."""
    rows = [(LABELS[m], SHAPES[m]) for m in painter.legend(has_p_d)]
    if painter.overlay.phase and caption(marks):
        rows.insert(0, ("phase", caption(marks)))
    return "\n".join(name for name, _ in rows), "\n".join(shape for _, shape in rows)


def caption(marks: Marks) -> str:
    """The phase in words, with the true support where it differs: the controller's phase
    changes before a foot lifts or lands."""
    if not 0 <= marks.phase < len(PHASES):
        return ""
    text = PHASES[marks.phase]
    return text if marks.support in (-1, marks.phase) else f"{text} ({FEET[marks.support]})"


class Painter:
    """Adds the overlay's geoms to a MuJoCo scene (after `mjv_updateScene`, or a viewer's
    `user_scn`), posed from `data` (its kinematics current)."""

    def __init__(self, model: mujoco.MjModel, cells: tuple[str, ...], overlay: Overlay) -> None:
        self.overlay = overlay
        self.cell_sites = np.array([model.sensor(c).objid[0] for c in cells])
        planes = np.flatnonzero(model.geom_type == mujoco.mjtGeom.mjGEOM_PLANE)
        self.floor = int(planes[0])
        names = {model.site(i).name for i in range(model.nsite)}
        self.soles = [model.site(s).id for s in SOLE_SITES] if set(SOLE_SITES) <= names else []
        self.options = mujoco.MjvOption()
        self.options.flags[mujoco.mjtVisFlag.mjVIS_TRANSPARENT] = bool(overlay.marks)

    def legend(self, has_p_d: bool) -> tuple[str, ...]:
        """The marks drawn, in their legend's order: `P_d` where the robot has soles and the
        controller one (`has_p_d`)."""
        return tuple(m for m in self.overlay.marks if m != "p_d" or (has_p_d and self.soles))

    def draw(self, scene: mujoco.MjvScene, data: mujoco.MjData, marks: Marks) -> None:
        """Append the marks the overlay asks for to `scene`, as far as it has room."""
        normal = data.geom_xmat[self.floor].reshape(3, 3)[:, 2]
        origin = data.geom_xpos[self.floor]

        def on_floor(point: np.ndarray) -> np.ndarray:
            return point - ((point - origin) @ normal - LIFT_M) * normal

        cells = data.site_xpos[self.cell_sites]
        total = float(marks.loads.sum())
        if self.overlay.cop and total > 0.0:
            cop = on_floor(marks.loads @ cells / total)
            _add(scene, mujoco.mjtGeom.mjGEOM_CYLINDER, "cop", cop, cop + 0.001 * normal)
        if self.overlay.p_d and self.soles and math.isfinite(marks.p_d):
            sole = self.soles[marks.p_d_sole]
            axes = data.site_xmat[sole].reshape(3, 3)
            centre = data.site_xpos[sole] + marks.p_d * axes[:, 1]
            if math.isfinite(marks.p_d_x):
                point = on_floor(centre + marks.p_d_x * axes[:, 0])
                _add(scene, mujoco.mjtGeom.mjGEOM_SPHERE, "p_d", point, point)
            half = P_D_HALF_M * axes[:, 0]
            _add(
                scene,
                mujoco.mjtGeom.mjGEOM_CAPSULE,
                "p_d",
                on_floor(centre - half),
                on_floor(centre + half),
            )
        if self.overlay.loads:
            lengths = ARROW_M_PER_N * np.minimum(marks.loads, ARROW_MAX_N)
            for cell, length in zip(cells, lengths, strict=True):
                if length > 2.0 * LINE_M:
                    base = on_floor(cell)
                    _add(scene, mujoco.mjtGeom.mjGEOM_ARROW, "loads", base, base + length * normal)


def _add(scene: mujoco.MjvScene, kind: int, mark: str, start: np.ndarray, end: np.ndarray) -> None:
    """One geom from `start` to `end` in `mark`'s colour: a disc (cylinder) of the CoP's radius,
    a sphere at `start`, or a capsule or arrow of `LINE_M` between the two."""
    if scene.ngeom >= scene.maxgeom:
        return
    geom = scene.geoms[scene.ngeom]
    rgba = np.array([*COLOURS[mark], 255]) / 255.0
    width = COP_RADIUS_M if kind == mujoco.mjtGeom.mjGEOM_CYLINDER else LINE_M
    if kind == mujoco.mjtGeom.mjGEOM_SPHERE:
        mujoco.mjv_initGeom(geom, kind, np.full(3, 2.0 * LINE_M), start, np.eye(3).ravel(), rgba)
    else:
        mujoco.mjv_initGeom(geom, kind, np.zeros(3), np.zeros(3), np.eye(3).ravel(), rgba)
        mujoco.mjv_connector(geom, kind, width, start, end)
    geom.emission = 0.6
    scene.ngeom += 1
