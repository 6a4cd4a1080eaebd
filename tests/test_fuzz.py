"""Random input through the settings loaders and the command line: a clean error (ConfigError,
or argparse's exit 2) or a valid result, never another exception. Only cheap work runs: the
loaders, `stability`, and `run` of 0.01 s."""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any

from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from biped_sim.cli import main
from biped_sim.errors import BipedSimError
from biped_sim.run_settings import load_settings
from biped_sim.sweeping.spec_file import load_spec

FUZZ = settings(
    max_examples=int(os.environ.get("FUZZ_EXAMPLES", "60")),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)

KEYS = (
    "seconds",
    "slope_deg",
    "cross_slope_deg",
    "friction",
    "force_n",
    "push.impulse_ns",
    "push.start_s",
    "payload_kg",
    "noise_n",
    "seed",
    "faults",
    "hardware.actuators",
    "hardware.armature_scale",
    "hardware.latency_s",
    "hardware.encoder_counts",
    "hardware.load_cell_rate_hz",
    "hardware.adc_bits",
    "success.settle",
    "model",
    "controller",
    "balance.kp",
    "balance.kf",
    "balance.kd",
    "gravity",
    "rate_hz",
    "filter.cutoff_hz",
    "tuning.enabled",
    "type",
)
"""Keys the settings have (and some the loader must refuse for a scenario's model)."""

scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(2**70), max_value=2**70),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=8),
)
values = st.recursive(
    scalars,
    lambda inner: st.one_of(
        st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=6), inner, max_size=3)
    ),
    max_leaves=8,
)
keys = st.one_of(
    st.sampled_from(KEYS),
    st.builds(lambda k, sub: f"{k}.{sub}", st.sampled_from(KEYS), st.text(max_size=5)),
    st.text(max_size=10),
)


@FUZZ
@given(
    scenario=st.sampled_from(["pendulum", "stand", "flat", "no_such"]),
    overrides=st.dictionaries(keys, values, max_size=4),
    controller=st.one_of(st.none(), st.sampled_from(["pendulum", "walk", "stand", ""])),
)
def test_load_settings_gives_settings_or_a_config_error(
    scenario: str, overrides: dict[str, Any], controller: str | None
) -> None:
    try:
        load_settings(scenario, overrides, controller)
        event("valid")
    except BipedSimError:
        event("ConfigError")


def toml_value(v: Any) -> str:
    """`v` written as TOML (None, which TOML lacks, as an empty inline table)."""
    if v is None:
        return "{}"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float) and not math.isfinite(v):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf")
    if isinstance(v, int | float):
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)  # JSON's escapes are TOML's basic string's
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return "{" + ", ".join(f"{json.dumps(k)} = {toml_value(x)}" for k, x in v.items()) + "}"


TABLES = ("set", "grid", "random", "variants", "success")
numbers = st.floats(min_value=-50, max_value=50, allow_nan=False) | st.integers(-3, 30)
spec_values = st.one_of(
    values,
    st.lists(numbers, min_size=0, max_size=3),  # a grid's list or a random range
    st.dictionaries(st.sampled_from(KEYS), numbers, max_size=2),  # a variant
)
specs = st.fixed_dictionaries(
    {},
    optional={
        "scenario": st.sampled_from(["pendulum", "stand", "nope"]) | st.text(max_size=5),
        "controller": st.sampled_from(["pendulum", "walk"]),
        "seconds": numbers | values,
        "samples": st.integers(-2, 5),
        **{
            t: st.dictionaries(st.sampled_from(KEYS) | st.text(max_size=6), spec_values, max_size=3)
            for t in TABLES
        },
    },
)


def toml_text(spec: dict[str, Any]) -> str:
    lines = [f"{json.dumps(k)} = {toml_value(v)}" for k, v in spec.items() if k not in TABLES]
    for table in TABLES:
        if table in spec:
            lines.append(f"[{table}]")
            lines += [f"{json.dumps(k)} = {toml_value(v)}" for k, v in spec[table].items()]
    return "\n".join(lines) + "\n"


@FUZZ
@given(spec=specs, garbage=st.one_of(st.just(""), st.text(max_size=20)), where=st.integers(0, 200))
def test_load_spec_gives_a_spec_or_a_config_error(
    spec: dict[str, Any], garbage: str, where: int
) -> None:
    text = toml_text(spec)
    text = text[:where] + garbage + text[where:]  # now and then not TOML at all
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "spec.toml"
        path.write_text(text)
        try:
            load_spec(path)
            event("valid")
        except BipedSimError:
            event("ConfigError")


def run_cli(argv: list[str]) -> tuple[int, str, str]:
    """`main(argv)` in a scratch folder: (exit code, stdout, stderr); argparse's exit is 2."""
    out, err = io.StringIO(), io.StringIO()
    here = os.getcwd()
    with tempfile.TemporaryDirectory() as tmp:
        os.chdir(tmp)
        try:
            with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
                try:
                    code = main(argv)
                except SystemExit as e:
                    code = e.code if isinstance(e.code, int) else 2
        finally:
            os.chdir(here)
    return code, out.getvalue(), err.getvalue()


def check_exit(code: int, err: str) -> None:
    event(f"exit {code}")
    assert code in (0, 1, 2)
    if code == 2:
        lines = err.splitlines()
        assert len(lines) == 1 and " error: " in lines[0], err


texts = st.one_of(
    st.text(max_size=12).filter(lambda s: not s.startswith("-")),
    st.floats().map(repr),
    st.integers().map(str),
    st.sampled_from(["1e308", "-0", "nan", "inf", "1,2,3", "1e308,0,-1e308", "nan,0,0", "x.json"]),
)
STABILITY_FLAGS = ("--kp", "--kd", "--kf", "--gravity", "--force", "--controller", "--json")
RUN_FLAGS = (
    "--slope",
    "--cross-slope",
    "--force",
    "--push",
    "--payload",
    "--friction",
    "--noise",
    "--seed",
    "--set",
    "--controller",
    "--json",
    "--plot-window",
)


def flags(names: tuple[str, ...]) -> st.SearchStrategy[list[str]]:
    pairs = st.lists(st.tuples(st.sampled_from(names), texts), max_size=4)
    return pairs.map(lambda ps: [f"{f}={v}" for f, v in ps])


@FUZZ
@given(argv=flags(STABILITY_FLAGS))
def test_stability_on_random_flags_is_an_answer_or_one_line(argv: list[str]) -> None:
    check_exit(*run_cli(["stability", *argv])[::2])


@FUZZ
@given(
    scenario=st.sampled_from(["pendulum", "stand", "flat"]),
    argv=flags(RUN_FLAGS),
    sets=st.lists(st.tuples(keys, values.map(toml_value)), max_size=2),
)
def test_a_short_run_on_random_flags_is_an_outcome_or_one_line(
    scenario: str, argv: list[str], sets: list[tuple[str, str]]
) -> None:
    """Always 0.01 s: `--seconds` is applied after every `--set`."""
    more = [f"--set={k}={v}" for k, v in sets]
    check_exit(*run_cli(["run", scenario, *argv, *more, "--quiet", "--seconds", "0.01"])[::2])
