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
