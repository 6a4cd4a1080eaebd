"""A controller of one's own from a controller file (`type = "python"`): its settings and its
factory."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Literal

from pydantic import ConfigDict, Field

from biped_sim.control.settings import Filter
from biped_sim.plugins import load_class
from biped_sim.settings_files import _Settings

if TYPE_CHECKING:
    from biped_sim.sim.controller import Controller


class PythonController(_Settings):
    """A controller of one's own: `class` names it, `module:Class` (importable) or
    `file.py:Class` (relative to the controller file), built as `Class(**params)`; it implements
    `sim.controller.Controller`. Loading such a file runs that code."""

    model_config = ConfigDict(
        extra="forbid", frozen=True, strict=True, allow_inf_nan=False, populate_by_name=True
    )

    type: Literal["python"]  # a class of one's own
    class_: str = Field(alias="class", min_length=1)  # "module:Class" or "file.py:Class"
    params: dict[str, Any] = Field(default_factory=dict)  # the class's keyword arguments
    rate_hz: float = Field(1000.0, gt=0.0, le=2000.0)  # [Hz] control rate
    filter: Filter = Filter()


def python_controller(settings: PythonController) -> Controller:
    """A `type = "python"` controller file: its `class`, built with its `params`."""
    return load_class(settings.class_, f"controller class {settings.class_}")(**settings.params)
