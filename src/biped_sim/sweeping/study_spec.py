"""Study specs: a spec whose analysis runs its own stages (`registry.STUDIES`) from the spec's
`[study]` table, typed by the analysis, in place of a grid's runs:

    analysis = "convergence"
    [study]
    walk_s = 60.0
    ...

`biped-sim sweep` writes the study's runs, judged, to `DIR/<spec>.json`; where that file is there,
it judges and tabulates it again without running (as a sweep resumes from its results file)."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from biped_sim.errors import ConfigError
from biped_sim.paths import SWEEP_DIR
from biped_sim.settings_files import _Settings, read_layered, validate


class StudyFile(_Settings):
    """A study spec's top level."""

    analysis: str
    study: dict[str, Any]


@dataclass(frozen=True)
class StudySpec:
    """A validated study spec: its analysis's name and its typed `[study]` table."""

    path: Path
    analysis: str
    plan: Any  # the analysis's `Study.plan` schema, validated


def is_study(path: Path) -> bool:
    """The spec at `path` names a study (`registry.STUDIES`) as its analysis."""
    from biped_sim.sweeping.registry import STUDIES

    return read_layered(path, SWEEP_DIR, "sweep spec").get("analysis") in STUDIES


def load_study(path: Path, sets: dict[str, Any] | None = None) -> StudySpec:
    """Read and check a study spec; `sets` (`--set KEY=VALUE`) replace keys of its `[study]`
    table. Each error is one line naming the spec or flag, the key and what was expected."""
    from biped_sim.sweeping.registry import STUDIES

    source = str(path)
    data: StudyFile = validate(StudyFile, read_layered(path, SWEEP_DIR, "sweep spec"), source)
    schema = STUDIES[data.analysis].plan
    try:
        plan = validate(schema, data.study, source)
    except ConfigError as e:
        raise ConfigError(source, f"study.{e.key}" if e.key else "study", e.expected) from None
    for key, value in (sets or {}).items():  # each alone, so that an error names its key
        try:
            validate(schema, data.study | {key: value}, "--set")
        except ConfigError as e:
            raise ConfigError("--set", key, e.expected) from None
    if sets:
        plan = validate(schema, data.study | sets, "--set")
    return StudySpec(path, data.analysis, plan)


def saved_study(path: Path, spec: StudySpec) -> dict[str, Any]:
    """The study `sweep` wrote to `path` for `spec`, or a one-line `ConfigError`: the file must
    hold the runs of the spec's `[study]` as it is now."""
    try:
        out = json.loads(path.read_text())
    except OSError as e:
        raise ConfigError(str(path), None, f"cannot read it ({e.strerror})") from None
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        raise ConfigError(str(path), None, f"expected a study's JSON ({e})") from None
    if not isinstance(out, dict) or not {"plan", "rows"} <= out.keys():
        raise ConfigError(str(path), None, "expected a study written by `biped-sim sweep`")
    if out["plan"] != spec.plan.model_dump(mode="json"):
        raise ConfigError(
            str(path),
            "plan",
            f"expected the runs of {spec.path.stem}'s [study] as it is now (it differs: move "
            "the file away to run the study again)",
        )
    return out
