"""Settings files: found by name or path, read from TOML, layered on a `base` file, set by dotted
keys (`--set balance.kf=-0.2`) and validated against a typed schema, each problem one line naming
the file, the key and what was expected (a `ConfigError`)."""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, TypeAdapter, ValidationError

from biped_sim.errors import ConfigError
from biped_sim.paths import CONTROLLER_DIR


class _Settings(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


def resolve(name_or_path: str, directory: Path, what: str) -> Path:
    """Find a settings file by name in `directory`, or as a path."""
    path = Path(name_or_path)
    candidates = [path] if path.suffix == ".toml" else [directory / f"{name_or_path}.toml", path]
    for candidate in candidates:
        if candidate.is_file():
            return candidate
    names = ", ".join(sorted(p.stem for p in directory.glob("*.toml")))
    raise ConfigError(
        name_or_path,
        None,
        f"no such {what} file (expected a name in {directory.name}/: {names}; or a path)",
    )


def read_toml(path: Path) -> dict[str, Any]:
    """Parse a TOML file, turning syntax errors into one-line `ConfigError`s."""
    try:
        with path.open("rb") as f:
            return tomllib.load(f)
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(str(path), None, f"malformed TOML ({e})") from None
    except UnicodeDecodeError as e:
        raise ConfigError(
            str(path),
            None,
            f"expected a UTF-8 text file (byte {e.object[e.start]:#04x} at offset {e.start})",
        ) from None
    except OSError as e:
        raise ConfigError(str(path), None, f"cannot read ({e.strerror})") from None


def read_layered(
    path: Path, directory: Path, what: str, seen: tuple[Path, ...] = ()
) -> dict[str, Any]:
    """A settings file's table, on top of its `base` file's when it names one (a name in
    `directory`, or a `.toml` path from the file's folder): tables merged key by key, the
    file's values winning."""
    data = read_toml(path)
    base = data.pop("base", None)
    if base is None:
        return data
    if not isinstance(base, str) or not base:
        raise ConfigError(str(path), "base", f"expected a {what}'s name or path (got {base!r})")
    name = str(path.parent / base) if Path(base).suffix == ".toml" else base
    try:
        base_path = resolve(name, directory, what)
    except ConfigError as e:
        raise ConfigError(str(path), "base", str(e)) from None
    if base_path.resolve() in (path.resolve(), *seen):
        raise ConfigError(str(path), "base", f"expected no cycle of base files (at {base})")
    return _merged(read_layered(base_path, directory, what, (*seen, path.resolve())), data)


def read_controller(path: Path) -> dict[str, Any]:
    """A controller file's table on its `base` (`read_layered`, a name in controllers/)."""
    return read_layered(path, CONTROLLER_DIR, "controller")


def _merged(base: dict[str, Any], data: dict[str, Any]) -> dict[str, Any]:
    out = _deep_copy(base)
    for key, value in data.items():
        both = isinstance(value, dict) and isinstance(out.get(key), dict)
        out[key] = _merged(out[key], value) if both else value
    return out


def validate(kind: Any, data: dict[str, Any], source: str) -> Any:
    """Validate `data` against `kind`; the first problem becomes a one-line `ConfigError`."""
    try:
        return TypeAdapter(kind).validate_python(data)
    except ValidationError as e:
        err = e.errors()[0]
        key = ".".join(str(p) for p in err["loc"]) or None
        kind_ = err["type"]
        if kind_ == "extra_forbidden":
            expected = "unknown key"
        elif kind_ == "missing":
            expected = "missing (required)"
        elif kind_ in ("too_short", "too_long"):
            length = err["ctx"]["min_length" if kind_ == "too_short" else "max_length"]
            expected = f"expected {length} numbers (got {err['input']!r})"
        else:
            msg = err["msg"].removeprefix("Input should be ")
            expected = f"expected {msg[0].lower()}{msg[1:]} (got {err['input']!r})"
        raise ConfigError(source, key, expected) from None


def apply_overrides(data: dict[str, Any], overrides: dict[str, Any], source: str) -> dict[str, Any]:
    """Set dotted keys (`balance.kf`) in a nested dict; the result is validated by the caller."""
    out = _deep_copy(data)
    for dotted, value in overrides.items():
        node = out
        *parents, leaf = dotted.split(".")
        for part in parents:
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                raise ConfigError(source, dotted, f"'{part}' is not a table")
            node = child
        node[leaf] = value
    return out


def _deep_copy(data: dict[str, Any]) -> dict[str, Any]:
    return {k: _deep_copy(v) if isinstance(v, dict) else v for k, v in data.items()}


def parse_set_value(text: str) -> Any:
    """A `--set` value as TOML (`0.4`, `true`, `"eq1"`, `[1, 2]`); bare words are strings."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def is_number(v: Any) -> bool:
    """A number of a settings file (an int or a float, not a bool)."""
    return isinstance(v, int | float) and not isinstance(v, bool)
