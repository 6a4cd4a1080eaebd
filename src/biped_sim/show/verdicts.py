"""A frontier table as a figure: its cells coloured by their runs' verdicts (walked, unsettled
or missed the criterion, fell), a replicated cell split by its verdicts' shares with its walks'
count of its runs written in it."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches
import matplotlib.pyplot as plt
import numpy as np

from biped_sim.show.heatmap import COLOURS
from biped_sim.studies.frontier import VERDICTS, VerdictGrid

CELLS_PER_ROW = 16  # panels side by side while their columns add up to at most this


def plot_verdicts(grids: list[VerdictGrid], path: str | Path, title: str) -> None:
    """The panels of `grids` side by side (wrapped at CELLS_PER_ROW columns of cells), each cell
    stacked by its runs' verdicts, a legend of the verdicts below."""
    per_row = max(1, min(len(grids), CELLS_PER_ROW // len(grids[0].columns)))
    rows = math.ceil(len(grids) / per_row)
    height = max(len(g.rows) for g in grids)
    width = max(len(g.rows[0]) for g in grids)  # the row labels' room
    fig, axes = plt.subplots(
        rows,
        per_row,
        figsize=(
            max(7.0, 0.42 * per_row * len(grids[0].columns) + 0.07 * width * per_row + 0.6),
            (0.34 * height + 0.9) * rows + 0.8,
        ),
        squeeze=False,
        layout="constrained",
    )
    for ax, grid in zip(axes.flat, grids, strict=False):
        _panel(ax, grid)
    for ax in axes.flat[len(grids) :]:
        ax.set_visible(False)
    handles = [
        matplotlib.patches.Patch(facecolor=c, edgecolor="0.4", label=v)
        for c, v in zip(COLOURS, VERDICTS, strict=True)
    ]
    fig.legend(handles=handles, loc="outside lower center", ncol=len(VERDICTS), fontsize=8)
    fig.suptitle(title, fontsize=9)
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _panel(ax: plt.Axes, grid: VerdictGrid) -> None:
    """One grid: a cell per (row, column), its verdicts' shares stacked from the top, walked
    first, "walked/runs" written in a cell of more than one run."""
    ny, nx, _ = grid.runs.shape
    for j, i in itertools.product(range(ny), range(nx)):
        counts = grid.runs[j, i]
        total = int(counts.sum())
        if not total:
            continue
        bottom = j - 0.5
        for share, colour in zip(counts / total, COLOURS, strict=True):
            ax.add_patch(
                matplotlib.patches.Rectangle((i - 0.5, bottom), 1.0, share, facecolor=colour)
            )
            bottom += share
        ax.add_patch(
            matplotlib.patches.Rectangle((i - 0.5, j - 0.5), 1, 1, fill=False, edgecolor="w")
        )
        if total > 1:
            ax.text(i, j, f"{counts[0]}/{total}", ha="center", va="center", fontsize=6.5)
    ax.set_xlim(-0.5, nx - 0.5)
    ax.set_ylim(ny - 0.5, -0.5)  # the first row on top, as in the table
    ax.set_xticks(np.arange(nx), grid.columns, fontsize=7, rotation=90 if nx > 8 else 0)
    ax.set_yticks(np.arange(ny), grid.rows, fontsize=7)
    ax.set_xlabel(grid.names[1], fontsize=8)
    ax.set_ylabel(grid.names[0], fontsize=8)
    if grid.title:
        ax.set_title(grid.title, fontsize=8)
    ax.tick_params(length=0)
    for side in ax.spines.values():
        side.set_visible(False)
