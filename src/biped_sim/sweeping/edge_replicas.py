"""The runs at an edge of success, for a spec's `edge_replicas`: each run's verdict over its
replicas, the runs whose verdict differs from a grid neighbour's, and the rows that are a spec's
own runs or their replicas, in the spec's order."""

from __future__ import annotations

from typing import Any

from biped_sim.settings_files import is_number
from biped_sim.sweeping.spec import REPLICA, VARIANT, Run, SweepSpec, run_key


def verdicts(
    spec: SweepSpec, rows: list[dict[str, Any]]
) -> tuple[dict[str, bool | None], set[str]]:
    """Each run's verdict as a results file's `rows` show it, by run key: its success, or
    where it has edge replicas, True if all of them and the plain run (what the command
    gives) succeeded, False if none did, None if they differ; and the runs that have
    replicas."""
    single: dict[str, bool] = {}
    copies: dict[str, list[bool]] = {}
    for row in rows:
        overrides = dict(row["overrides"])
        k = overrides.pop(REPLICA, 0)
        success = row["success"] is True
        if not k:
            single[run_key(overrides)] = success
        elif k <= spec.edge_replicas:
            copies.setdefault(run_key(overrides), []).append(success)
    out: dict[str, bool | None] = dict(single)
    for key, said in copies.items():
        said = said + [single[key]] if key in single else said
        out[key] = said[0] if len(set(said)) == 1 else None
    return out, set(copies)


def at_edges(spec: SweepSpec, rows: list[dict[str, Any]]) -> list[Run]:
    """The replicas 1 to `edge_replicas` of each run at an edge: one whose verdict
    (`verdicts`) differs from a neighbour's along a numeric axis of the grid (the other
    values equal; with `[cells]`, also the first variant's run and, of that, the other
    variants'), and each run replicated before. As replicas move an edge (a cell that
    walked alone falls in most of its replicas), its new neighbours join in turn."""
    verdict, replicated = verdicts(spec, rows)
    runs = spec.runs()
    by_params = {run_key(r.params): r for r in runs}
    numeric = {k: sorted(v) for k, v in spec.grid.items() if all(map(is_number, v))}
    variants = list(spec.variants) if spec.cells else []

    def neighbours(run: Run) -> list[Run]:
        out = []
        if variants:
            others = variants[1:] if run.params[VARIANT] == variants[0] else variants[:1]
            out += [by_params[run_key(run.params | {VARIANT: v})] for v in others]
        for name, values in numeric.items():
            i = values.index(run.params[name])
            for j in (i - 1, i + 1):
                if 0 <= j < len(values):
                    other = by_params.get(run_key(run.params | {name: values[j]}))
                    out += [other] if other is not None else []
        return out

    def at_edge(run: Run) -> bool:
        if run.key in replicated:
            return True
        if run.key not in verdict:
            return False
        return any(n.key in verdict and verdict[n.key] != verdict[run.key] for n in neighbours(run))

    return [
        Run(r.params | {REPLICA: k}, r.overrides | {REPLICA: k})
        for r in runs
        if at_edge(r)
        for k in range(1, spec.edge_replicas + 1)
    ]


def own(spec: SweepSpec, rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The rows of a results file that are this spec's runs or their edge replicas."""
    keys = {r.key for r in spec.runs()}

    def base(row: dict[str, Any]) -> str:
        overrides = dict(row["overrides"])
        if 0 < overrides.get(REPLICA, 0) <= spec.edge_replicas:
            del overrides[REPLICA]
        return run_key(overrides)

    return [r for r in rows if base(r) in keys]


def in_order(spec: SweepSpec, rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The rows of the spec's own runs in the order the spec lists them, each followed by its
    edge replicas (`edge_replicas`) in their order."""
    by_run: dict[str, list[tuple[int, dict[str, Any]]]] = {}
    for r in rows:
        overrides = dict(r["overrides"])
        k = overrides.pop(REPLICA, 0) if spec.edge_replicas else 0
        by_run.setdefault(run_key(overrides), []).append((k, r))
    return [
        r for run in spec.runs() for _, r in sorted(by_run.get(run.key, []), key=lambda x: x[0])
    ]
