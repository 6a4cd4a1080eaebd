"""Every key of a settings schema with its type, default, bounds and meaning, read from the typed
settings themselves: the meaning (and unit, `[s]`) is the comment beside the field in its class,
or the docstring of a table's class. The docs' settings reference is made of these rows, so a new
key appears there by itself."""

from __future__ import annotations

import ast
import inspect
import io
import textwrap
import tokenize
import types
import typing
from dataclasses import dataclass
from functools import cache
from typing import Any

from annotated_types import Ge, Gt, Le, Lt, MaxLen, MinLen
from pydantic import BaseModel
from pydantic_core import PydanticUndefined

BOUNDS = ((Ge, "ge", ">="), (Gt, "gt", ">"), (Le, "le", "<="), (Lt, "lt", "<"))
"""The numeric constraints a row shows, with their symbols."""


@dataclass(frozen=True)
class Key:
    """One settings key: its dotted name, its type and default as TOML would write them, its
    bounds, and what it means."""

    name: str
    type: str
    default: str
    bounds: str
    meaning: str


@cache
def _comments(cls: type) -> dict[str, str]:
    """Each field of `cls` by name: the comments on its lines, or on the comment lines just above."""
    source = textwrap.dedent(inspect.getsource(cls))
    by_line: dict[int, str] = {}
    for tok in tokenize.generate_tokens(io.StringIO(source).readline):
        if tok.type == tokenize.COMMENT:
            by_line[tok.start[0]] = tok.string.lstrip("#").strip()
    lines = source.splitlines()
    out = {}
    for node in ast.parse(source).body[0].body:  # type: ignore[attr-defined]
        if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            first = node.lineno
            while first - 1 in by_line and lines[first - 2].lstrip().startswith("#"):
                first -= 1
            span = range(first, (node.end_lineno or node.lineno) + 1)
            text = [by_line[n] for n in span if n in by_line]
            out[node.target.id] = " ".join(t for t in text if t)
    return out


def type_name(annotation: Any) -> str:
    """A field's type as a reader of the TOML file meets it."""
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if origin is typing.Literal:
        return " | ".join(repr(a).replace("'", '"') for a in args)
    if origin in (typing.Union, types.UnionType):
        return " | ".join(type_name(a) for a in args)
    if origin is typing.Annotated:
        return type_name(args[0])
    if origin in (list, tuple):
        return f"list of {type_name(args[0])}" if args else "list"
    if origin is dict:
        return "table"
    if annotation is type(None):
        return "none"
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return "table"
    return getattr(annotation, "__name__", str(annotation))


def _default(field: Any) -> str:
    if field.default_factory is not None:
        value = field.default_factory()
    elif field.default is PydanticUndefined:
        return "required"
    else:
        value = field.default
    if isinstance(value, BaseModel):
        return "(table)"
    if value is None:
        return "unset"
    if isinstance(value, bool):
        return str(value).lower()
    return repr(value).replace("'", '"')


def _number(x: float) -> str:
    return str(int(x)) if float(x).is_integer() else f"{x:g}"


def _bounds(field: Any) -> str:
    meta = field.metadata
    out = [
        f"{sym} {_number(getattr(m, a))}"
        for m in meta
        for kind, a, sym in BOUNDS
        if isinstance(m, kind)
    ]
    low = next((m.min_length for m in meta if isinstance(m, MinLen)), 0)
    high = next((m.max_length for m in meta if isinstance(m, MaxLen)), None)
    if high is not None:
        out.append(f"{low} items" if low == high else f"{low}-{high} items")
    elif low:
        out.append(f"length >= {low}")
    return ", ".join(out)


def _tables(annotation: Any) -> list[type[BaseModel]]:
    """The settings classes a field's value is a table (or a list of tables) of."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return [t for a in typing.get_args(annotation) for t in _tables(a)]


def keys(schema: type[BaseModel], prefix: str = "") -> list[Key]:
    """Every key of `schema`, tables expanded (`push.start_s`; a list of tables as `faults[]`)."""
    out = []
    comments = _comments(schema)
    for name, field in schema.model_fields.items():
        dotted = f"{prefix}{field.alias or name}"
        tables = _tables(field.annotation)
        meaning = comments.get(name, "")
        if tables and not meaning:
            meaning = (inspect.getdoc(tables[0]) or "").split("\n\n")[0].replace("\n", " ")
        kind = type_name(field.annotation)
        out.append(Key(dotted, kind, _default(field), _bounds(field), meaning))
        listed = typing.get_origin(field.annotation) is list
        for table in tables:
            out += keys(table, f"{dotted}[]." if listed else f"{dotted}.")
    return out
