"""Exceptions for bad input: each names the file, the field and what was expected."""

from __future__ import annotations


class FireUGVError(Exception):
    """Base class of every error fireugv raises for bad input."""


class MapError(FireUGVError, ValueError):
    """A map file is malformed or inconsistent.

    The message reads ``<file>: <field>: expected <what>, got <value>``.
    """

    def __init__(self, source: str, field: str, message: str):
        self.source = str(source)
        self.field = field
        super().__init__(
            f"{self.source}: {field}: {message}" if field else f"{self.source}: {message}"
        )


class ConfigError(FireUGVError, ValueError):
    """A configuration file or override is malformed."""


class LogFormatError(FireUGVError, ValueError):
    """A sensor log or trajectory file is malformed.

    The message reads ``<file>:<line number>: <MESSAGE TYPE>: expected ..., got ...`` (the line
    number 1-based), or ``<file>: <message>`` for what is wrong with the file as a whole.
    """

    def __init__(self, source: str, line: int | None, kind: str, message: str):
        self.source = str(source)
        self.line = line
        self.kind = kind
        where = self.source if line is None else f"{self.source}:{line}"
        super().__init__(f"{where}: {kind}: {message}" if kind else f"{where}: {message}")
