"""Writing problem data (the dict `problem_from_dict` reads) as a TOML problem file, with
comments: a header at the top and one comment block above any table.

Only what problem files hold is written: tables, arrays of tables (with sub-tables, e.g.
[supports.housing]), strings, booleans, integers, finite floats (repr: read back exactly) and
arrays of those. Strings are TOML basic strings (JSON's escapes are TOML's).
"""
from __future__ import annotations

import json
import math
import re

BARE_KEY = re.compile(r"^[A-Za-z0-9_\-]+$")
WIDTH = 94  # comment lines wrapped to this many characters (plus '# ')


def dumps(data, header=(), comments=None):
    """TOML text of `data` (a dict of tables and arrays of tables); `header` lines become
    '# ' comments at the top, `comments` maps a table's path (('materials', 'steel'),
    ('shaft', 0), ('supports', 1, 'housing'), ('rotor',)) to the comment lines above it.

    >>> print(dumps({"shaft": [{"length": "0.1 m", "elements": 2}]}, header=["a rotor"]))
    # a rotor
    <BLANKLINE>
    [[shaft]]
    length = "0.1 m"
    elements = 2
    <BLANKLINE>
    """
    comments = comments or {}
    lines = [_comment(text) for text in header]
    if lines:
        lines.append("")
    for key, value in data.items():
        if isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            for index, entry in enumerate(value):
                _table(lines, [key], entry, comments.get((key, index)), array=True,
                       path=(key, index), comments=comments)
        elif isinstance(value, dict) and value and all(isinstance(v, dict)
                                                       for v in value.values()):
            for name, entry in value.items():
                _table(lines, [key, name], entry, comments.get((key, name)),
                       path=(key, name), comments=comments)
        elif isinstance(value, dict):
            _table(lines, [key], value, comments.get((key,)), path=(key,), comments=comments)
        else:
            raise TypeError(f"top-level {key!r} must be a table or an array of tables")
    return "\n".join(lines).rstrip("\n") + "\n"


def _table(lines, keys, entry, comment, path, comments, array=False):
    import textwrap

    for text in _as_lines(comment):
        lines += [_comment(line) for line in
                  textwrap.wrap(text, WIDTH, subsequent_indent="  ") or [""]]
    name = ".".join(_key(k) for k in keys)
    lines.append(f"[[{name}]]" if array else f"[{name}]")
    nested = []
    for key, value in entry.items():
        if isinstance(value, dict):
            nested.append((key, value))
        else:
            lines.append(f"{_key(key)} = {_value(value)}")
    lines.append("")
    for key, value in nested:
        _table(lines, keys + [key], value, comments.get(path + (key,)), path=path + (key,),
               comments=comments)


def _as_lines(comment):
    if comment is None:
        return []
    return [comment] if isinstance(comment, str) else list(comment)


def _comment(text):
    return f"# {text}".rstrip()


def _key(key):
    return key if BARE_KEY.match(key) else _string(key)


def _string(text):
    """A TOML basic string: JSON's escapes (control characters as \\uXXXX), other characters
    as they are (JSON's surrogate pairs are no TOML), DEL escaped (TOML wants it so)."""
    return json.dumps(text, ensure_ascii=False).replace("\x7f", "\\u007f")


def _value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"{value!r} has no place in a problem file")
        return repr(value)
    if isinstance(value, str):
        return _string(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {type(value).__name__} to a problem file")
