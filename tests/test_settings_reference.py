"""The settings reference's rows, read from the typed settings: nested and listed tables, aliases,
defaults, bounds and the comments beside the fields."""

from __future__ import annotations

from biped_sim.control.python import PythonController
from biped_sim.scenario import Scenario
from biped_sim.settings_reference import keys


def test_a_row_per_key_with_its_type_default_bounds_and_meaning() -> None:
    rows = {r.name: r for r in keys(Scenario)}
    seconds = rows["seconds"]
    assert (seconds.type, seconds.default, seconds.bounds) == ("float", "required", "> 0, <= 600")
    assert seconds.meaning == "[s] simulated time"
    assert rows["push.start_s"].default == "1.0" and rows["push"].type == "table"
    assert rows["force_n"].bounds == "3 items" and rows["friction"].default == "unset"
    assert rows["faults[].kind"].type == '"dead" | "stuck" | "spikes"'
    assert rows["replica"].meaning.startswith("0: the run itself")  # the comment lines above it
    assert rows["hardware.encoder_counts"].bounds == ">= 0, <= 16777216"


def test_a_field_is_named_as_the_file_writes_it() -> None:
    rows = {r.name: r for r in keys(PythonController)}
    assert "class" in rows and "class_" not in rows
    assert rows["params"].default == "{}"
