"""Exceptions raised for bad input.

Every error that a user can cause (a malformed configuration, a bad command-line argument, a broken
record) is one of these.  The command line prints their message on one line and exits non-zero;
no traceback is shown.
"""


class SmartrotorError(ValueError):
    """Base class of all user-facing errors of smartrotor."""


class ConfigError(SmartrotorError):
    """A rotor configuration or campaign file is malformed (names the file and the key)."""


class InputError(SmartrotorError):
    """A function or command argument is outside its valid range."""


class RecordError(SmartrotorError):
    """A raw test record cannot be read or fails a fatal quality check (names file and channel).

    ``code`` is the quality code of the failure where the raiser knows it (e.g.
    ``"unsynchronised_channels"``), else None.
    """

    def __init__(self, message: str, code: str | None = None) -> None:
        super().__init__(message)
        self.code = code
