"""The job options: the fields of ``remesh.v1.JobOptions``, read from the proto's descriptor.

Every field of ``JobOptions`` (proto/remesh/v1/remesh.proto) is a keyword of
:meth:`Client.remesh`, :meth:`Client.remesh_file` and :meth:`Client.remesh_many` with the
field's own name, and a flag ``--name-with-dashes`` of ``python -m remesh_client``; nothing
here lists them, so a field added to the proto is an option at once. The values by the
field's type:

* bool: ``True`` / ``False``;
* int32 and double: a number (an int for int32; numpy scalars too; no bool);
* string: a str;
* an enum: the lowercase end of its value names after their common prefix
  (``Projection.PROJECTION_WALTON`` -> ``"walton"``; the ``*_UNSPECIFIED`` value is not a
  choice); an on/off enum (RepairMode) also takes ``True`` / ``False``;
* repeated int32 (feature_edges): index pairs, a sequence of pairs or an ``(N, 2)`` int array,
  sent flattened (a0, b0, a1, b1, ...).

An option left out, or given as None, is not sent: the server applies its default. There are
no range checks here: the server checks every value and its INVALID_ARGUMENT names the
option. The options, their ranges and defaults are listed in docs/OPTIONS.md and by
``remesh-client options --json``.

The earlier keyword names still work as aliases (:data:`ALIASES`), e.g. ``optimize`` for
``optimize_iterations``.
"""
from __future__ import annotations

import argparse
import os
from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Tuple

import numpy as np
from google.protobuf.descriptor import EnumDescriptor, FieldDescriptor

from .errors import invalid
from .remesh.v1 import remesh_pb2 as pb
from .remesh.v1.remesh_docs import FIELD_COMMENTS

__all__ = ["Option", "OPTIONS", "ALIASES", "KEYWORDS", "CLI_FLAG_ALIASES", "canonical",
           "job_options", "set_option", "add_arguments", "from_namespace", "read_pairs"]

#: Earlier keyword names (and CLI flags, with dashes) of the options -> the proto field.
ALIASES: Dict[str, str] = {
    "optimize": "optimize_iterations",
    "feature_angle": "feature_angle_deg",
    "evolve": "evolve_time",
    "dt": "evolve_dt",
}

_FD = FieldDescriptor
_INT_TYPES = (_FD.TYPE_INT32, _FD.TYPE_INT64, _FD.TYPE_UINT32, _FD.TYPE_UINT64,
              _FD.TYPE_SINT32, _FD.TYPE_SINT64, _FD.TYPE_FIXED32, _FD.TYPE_FIXED64,
              _FD.TYPE_SFIXED32, _FD.TYPE_SFIXED64)
_REAL_TYPES = (_FD.TYPE_DOUBLE, _FD.TYPE_FLOAT)


@dataclass(frozen=True)
class Option:
    """One job option: a field of JobOptions.

    ``kind`` is the type's name of ``remesh-client options --json``: "bool", "int", "real",
    "text", "choice" or "pairs". ``choices`` (choice only) maps each accepted name to the enum
    number, in the enum's order."""
    name: str
    kind: str
    descriptor: FieldDescriptor
    help: str
    aliases: Tuple[str, ...] = ()
    choices: Dict[str, int] = field(default_factory=dict)

    @property
    def flags(self) -> List[str]:
        """The CLI flags: ``--name-with-dashes``, then those of the aliases."""
        return ["--" + n.replace("_", "-") for n in (self.name, *self.aliases)]

    @property
    def on_off(self) -> bool:
        """A choice of exactly "on" and "off": True / False are accepted too."""
        return set(self.choices) == {"on", "off"}


def enum_choices(enum: EnumDescriptor) -> Dict[str, int]:
    """{lowercase name: number} of an enum's values without their common prefix (cut after an
    underscore: RefineOrder's REFINE_ORDER_NONE -> "none"), UNSPECIFIED left out."""
    names = [v.name for v in enum.values]
    prefix = os.path.commonprefix(names) if len(names) > 1 else names[0]
    prefix = prefix[:prefix.rfind("_") + 1]
    out = {}
    for v in enum.values:
        short = v.name[len(prefix):].lower()
        if short != "unspecified":
            out[short] = v.number
    return out


def _kind(f: FieldDescriptor) -> str:
    repeated = f.label == _FD.LABEL_REPEATED
    if repeated and f.type in _INT_TYPES:
        return "pairs"
    if not repeated:
        if f.type == _FD.TYPE_BOOL:
            return "bool"
        if f.type in _INT_TYPES:
            return "int"
        if f.type in _REAL_TYPES:
            return "real"
        if f.type == _FD.TYPE_STRING:
            return "text"
        if f.type == _FD.TYPE_ENUM:
            return "choice"
    raise TypeError(f"JobOptions.{f.name}: a field of this type is not supported as a job "
                    "option (remesh_client/options.py)")


def _build() -> Dict[str, Option]:
    aliases: Dict[str, List[str]] = {}
    for alias, target in ALIASES.items():
        aliases.setdefault(target, []).append(alias)
    out: Dict[str, Option] = {}
    previous_help = ""
    for f in pb.JobOptions.DESCRIPTOR.fields:
        kind = _kind(f)
        # A field without a comment shares the one before it ("min_edge ... / max_edge").
        text = FIELD_COMMENTS.get("JobOptions." + f.name, "") or previous_help
        previous_help = text
        out[f.name] = Option(name=f.name, kind=kind, descriptor=f, help=text,
                             aliases=tuple(aliases.pop(f.name, ())),
                             choices=enum_choices(f.enum_type) if kind == "choice" else {})
    if aliases:
        raise TypeError(f"ALIASES name no JobOptions field: {sorted(aliases)}")
    return out


#: Every job option by its proto field name, in the proto's field order.
OPTIONS: Dict[str, Option] = _build()
#: What the jobs' keywords accept: the field names and the aliases.
KEYWORDS = frozenset(OPTIONS) | frozenset(ALIASES)


def _valid_list() -> str:
    aliases = ", ".join(f"{a} = {t}" for a, t in ALIASES.items())
    return f"{', '.join(OPTIONS)} (aliases: {aliases})"


def canonical(keyword: str) -> str:
    """The proto field name of an option keyword (a name or an alias); RemeshError
    INVALID_ARGUMENT naming it and listing the valid ones when it is neither."""
    if keyword in OPTIONS:
        return keyword
    if keyword in ALIASES:
        return ALIASES[keyword]
    raise invalid(f"job options: unknown option {keyword!r}; the options: {_valid_list()}")


def _label(opt: Option, keyword: str) -> str:
    return opt.name if keyword == opt.name else f"{opt.name} ({keyword})"


def _wrong(opt: Option, keyword: str, value: Any, expected: str) -> Exception:
    return invalid(f"job options: {_label(opt, keyword)}: expected {expected}, got "
                   f"{type(value).__name__} {value!r}")


def _is_int(value: Any) -> bool:
    return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))


def _is_real(value: Any) -> bool:
    return _is_int(value) or isinstance(value, (float, np.floating))


def _pairs(opt: Option, keyword: str, value: Any) -> List[int]:
    expected = "index pairs: a sequence of (a, b) pairs or an (N, 2) int array"
    if isinstance(value, (str, bytes)):
        raise _wrong(opt, keyword, value, expected)
    try:
        a = np.asarray(value)
    except (TypeError, ValueError):
        raise _wrong(opt, keyword, value, expected) from None
    if a.size == 0:
        return []
    if a.ndim != 2 or a.shape[1] != 2 or not np.issubdtype(a.dtype, np.integer) or \
            a.dtype == np.bool_:
        raise _wrong(opt, keyword, value, expected)
    return [int(x) for x in a.reshape(-1)]


def set_option(msg: pb.JobOptions, keyword: str, value: Any) -> None:
    """Sets the option ``keyword`` (a name or an alias) of ``msg`` to ``value`` after checking
    its type (not its range: the server's); None leaves it unset. RemeshError
    INVALID_ARGUMENT naming the option for an unknown keyword or a value of the wrong type."""
    opt = OPTIONS[canonical(keyword)]
    if value is None:
        return
    kind = opt.kind
    v: Any
    if kind == "bool":
        if not isinstance(value, (bool, np.bool_)):
            raise _wrong(opt, keyword, value, "True or False")
        v = bool(value)
    elif kind == "int":
        if not _is_int(value):
            raise _wrong(opt, keyword, value, "an int")
        v = int(value)
    elif kind == "real":
        if not _is_real(value):
            raise _wrong(opt, keyword, value, "a number")
        v = float(value)
    elif kind == "text":
        if not isinstance(value, str):
            raise _wrong(opt, keyword, value, "a str")
        v = value
    elif kind == "choice":
        names = "|".join(opt.choices)
        if opt.on_off and isinstance(value, (bool, np.bool_)):
            value = "on" if value else "off"
        if not isinstance(value, str):
            raise _wrong(opt, keyword, value, ("True, False or " if opt.on_off else "") + names)
        if value.lower() not in opt.choices:
            raise invalid(f"job options: {_label(opt, keyword)}: {value!r} is not one of "
                          f"{names}")
        v = opt.choices[value.lower()]
    else:  # pairs
        flat = _pairs(opt, keyword, value)
        try:
            getattr(msg, opt.name).extend(flat)
        except ValueError as e:
            raise invalid(f"job options: {_label(opt, keyword)}: {e}") from None
        return
    try:
        setattr(msg, opt.name, v)
    except ValueError as e:  # an int beyond int32
        raise invalid(f"job options: {_label(opt, keyword)}: {value!r}: {e}") from None


def job_options(options: Mapping[str, Any]) -> pb.JobOptions:
    """The JobOptions of keyword options (names or aliases; None = not given): only the given
    fields are set. RemeshError INVALID_ARGUMENT for an unknown keyword, a value of the wrong
    type, or an option given twice (by its name and an alias)."""
    msg = pb.JobOptions()
    seen: Dict[str, str] = {}
    for keyword, value in options.items():
        name = canonical(keyword)
        if value is None:
            continue
        if name in seen:
            raise invalid(f"job options: {name} given twice (as {seen[name]} and {keyword})")
        seen[name] = keyword
        set_option(msg, keyword, value)
    return msg


# -- the CLI --

#: Flags of the CLI only, as remesh-client has them (its --features reads the pairs' file).
CLI_FLAG_ALIASES: Dict[str, Tuple[str, ...]] = {"feature_edges": ("--features",)}


def read_pairs(path: str) -> List[Tuple[int, int]]:
    """The index pairs of a text file as remesh-client reads it: one pair ``a b`` per line,
    ``#`` comments and blank lines skipped. argparse.ArgumentTypeError naming the line."""
    out: List[Tuple[int, int]] = []
    try:
        with open(path, encoding="utf-8") as fh:
            for n, line in enumerate(fh, 1):
                tok = line.split("#", 1)[0].split()
                if not tok:
                    continue
                try:
                    a, b = (int(t) for t in tok)
                except ValueError:
                    raise argparse.ArgumentTypeError(
                        f"{path} line {n}: expected two vertex indices, got {line.strip()!r}"
                    ) from None
                out.append((a, b))
    except OSError as e:
        raise argparse.ArgumentTypeError(f"cannot read {path!r}: {e.strerror}") from None
    return out


_METAVARS = {"int": "N", "real": "X", "text": "TEXT", "pairs": "FILE"}


def add_arguments(group: Any) -> None:
    """Adds one flag per option to an argparse parser or group: ``--name-with-dashes``, the
    aliases' flags and :data:`CLI_FLAG_ALIASES`, help from the proto's comment (pairs: a file,
    :func:`read_pairs`); options not given stay out of the namespace (:func:`from_namespace`)."""
    for opt in OPTIONS.values():
        text = opt.help
        if opt.kind == "pairs":
            text += " The CLI reads them from a text file: one pair 'a b' per line."
        kw: Dict[str, Any] = dict(dest=opt.name, default=argparse.SUPPRESS,
                                  help=text.replace("%", "%%"))
        if opt.kind == "bool":
            kw["action"] = "store_true"
        elif opt.kind == "choice":
            kw["choices"] = list(opt.choices)
        else:
            kw["type"] = {"int": int, "real": float, "text": str, "pairs": read_pairs}[opt.kind]
            kw["metavar"] = _METAVARS[opt.kind]
        group.add_argument(*opt.flags, *CLI_FLAG_ALIASES.get(opt.name, ()), **kw)


def from_namespace(ns: argparse.Namespace) -> Dict[str, Any]:
    """The job options given on the command line, {field name: value}."""
    return {k: v for k, v in vars(ns).items() if k in OPTIONS}
