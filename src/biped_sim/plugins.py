"""A user's code named in a controller file: `module:Class` (importable) or `file.py:Class`
(a path; relative paths from the controller file's folder). Loading it runs it, as any Python
plugin does."""

from __future__ import annotations

import importlib
import importlib.util
import sys
from pathlib import Path
from typing import Any

from biped_sim.errors import ConfigError


def absolute(spec: str, folder: Path) -> str:
    """`spec` with a relative `file.py` made absolute from `folder`; a module name unchanged."""
    where, sep, name = spec.rpartition(":")
    if sep and where.endswith(".py") and not Path(where).is_absolute():
        return f"{(folder / where).resolve()}:{name}"
    return spec


def load_class(spec: str, source: str) -> Any:
    """The class (or any callable) `spec` names; a one-line `ConfigError` naming `source`'s
    `class` key when it cannot be found or imported."""
    where, sep, name = spec.rpartition(":")
    if not sep or not where or not name:
        raise ConfigError(
            source, "class", f"expected 'module:Class' or 'file.py:Class' (got {spec!r})"
        )
    try:
        if where.endswith(".py"):
            path = Path(where)
            if not path.is_file():
                raise ConfigError(source, "class", f"no such file {where}")
            module_name = f"biped_sim_user_{path.stem}_{abs(hash(path))}"
            module = sys.modules.get(module_name)
            if module is None:
                loader = importlib.util.spec_from_file_location(module_name, path)
                assert loader is not None and loader.loader is not None
                module = importlib.util.module_from_spec(loader)
                sys.modules[module_name] = module
                loader.loader.exec_module(module)
        else:
            module = importlib.import_module(where)
    except ConfigError:
        raise
    except Exception as e:  # noqa: BLE001 (whatever the user's module raised, in one line)
        raise ConfigError(
            source, "class", f"cannot import {where} ({type(e).__name__}: {e})"
        ) from None
    found = getattr(module, name, None)
    if not callable(found):
        raise ConfigError(source, "class", f"{where} has no class {name}")
    return found
