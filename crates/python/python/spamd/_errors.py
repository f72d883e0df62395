"""The exceptions spamd raises (defined here, raised by the extension module)."""

from __future__ import annotations

from typing import Optional, Union


class SpamdError(ValueError):
    """Bad input: a value breaks one of spamd's rules.

    Attributes:
        field: the argument (or, in a buoy object or study, the JSON path of
            the value, e.g. ``"buoy.radius_m"``) that is wrong, when known.
        value: the value given (a float, or the text as written), when known.
        rule: the rule it breaks, e.g. ``"must be finite and > 0"``.
    """

    def __init__(
        self,
        message: str,
        field: Optional[str] = None,
        value: Union[float, str, None] = None,
        rule: Optional[str] = None,
    ) -> None:
        super().__init__(message)
        self.field = field
        self.value = value
        self.rule = rule


class SpamdFailure(RuntimeError):
    """Valid input that could not be carried out (I/O, an output folder that
    cannot be used, an internal error)."""
