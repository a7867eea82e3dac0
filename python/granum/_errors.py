"""The exceptions of granum, with the fields of the engine's messages.

The engine's input errors read ``FILE:LINE:COLUMN: KEY = VALUE: what is wrong; expected WHAT``
(src/granum/app/toml_reader.hpp); an override reads ``--set KEY=VALUE: ...``. InputError parses
that message into fields, so a script can tell which key of which file was wrong.
"""

from __future__ import annotations

import re
from typing import Optional

_LOCATED = re.compile(r"^(?P<file>.+?):(?P<line>\d+):(?P<column>\d+): (?P<rest>.*)$", re.S)
_SET = re.compile(r"^--set (?P<key>[^=\s]+)=(?P<value>[^:]*): (?P<rest>.*)$", re.S)
_KEY_VALUE = re.compile(r"^(?P<key>[A-Za-z_][\w.\[\]-]*) = (?P<value>.*?)(?:: | is | has )", re.S)
_QUOTED_KEY = re.compile(r"(?:unknown key|missing required key) '(?P<key>[^']*)'")
_BARE_KEY = re.compile(r"^'(?P<key>[^']*)': ")


class InputError(ValueError):
    """A value of the case is wrong: the same error and message as ``granum check`` gives.

    Fields (None where the message has none): ``file``, ``line``, ``column``, ``key`` (the full
    dotted path, ``material[2].density``), ``value`` (as TOML writes it), ``expected`` (what the
    key takes), ``problem`` (the message without its location).
    """

    file: Optional[str]
    line: Optional[int]
    column: Optional[int]
    key: Optional[str]
    value: Optional[str]
    expected: Optional[str]
    problem: str

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.message = message
        self.file = self.key = self.value = self.expected = None
        self.line = self.column = None
        rest = message
        m = _LOCATED.match(message)
        s = _SET.match(message)
        if s:
            self.file = "--set"
            self.key, self.value, rest = s.group("key"), s.group("value"), s.group("rest")
        elif m:
            self.file = m.group("file")
            self.line, self.column = int(m.group("line")), int(m.group("column"))
            rest = m.group("rest")
        else:
            head, sep, tail = message.partition(": ")
            if sep and " " not in head:
                self.file, rest = head, tail
        self.problem = rest
        kv = _KEY_VALUE.match(rest)
        if kv:
            # an override's message repeats the key: "--set k=v: k = v is out of range"
            self.key, self.value = kv.group("key"), kv.group("value")
        else:
            q = _QUOTED_KEY.search(rest) or _BARE_KEY.match(rest)
            if q:
                self.key = q.group("key")
        e = rest.rfind("expected ")
        if e >= 0:
            self.expected = rest[e + len("expected "):].rstrip()


class BlowUpError(RuntimeError):
    """The integration became unphysical (NaN, overlap beyond the limit, runaway speed); the
    message ranks the likely causes, as ``granum run`` prints them. run.json says ``blow_up``."""

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.message = message


class FileFormatError(ValueError):
    """A checkpoint or other binary file is corrupt, truncated or of another version."""

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.message = message
