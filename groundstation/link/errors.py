"""The link's errors: each says what went wrong and what to check, in one line.

The CLI turns every `LinkError` into a `groundstation.cli.UserError` (one line, exit 2).
"""
from __future__ import annotations


class LinkError(Exception):
    """Base of every error the link and the board client raise."""


class PortNotFound(LinkError):
    """The port or URL does not exist (or the URL scheme is unknown)."""


class PortPermissionDenied(LinkError):
    """The OS refused to open the port (Linux: not in the dialout group)."""


class PortBusy(LinkError):
    """Another program holds the port."""


class PortOpenFailed(LinkError):
    """Any other reason the port could not be opened."""


class NoHello(LinkError):
    """The port opened but no HELLO came from the board in time."""


class VersionMismatch(LinkError):
    """The board's protocol version or schema hash differs from this ground station's."""


class LinkDown(LinkError):
    """A frame could not be sent: the link is not connected."""


class RequestTimeout(LinkError):
    """No ACK came for a request after every retry."""


class BoardRefused(LinkError):
    """The board answered a request with a Result other than OK."""

    def __init__(self, message: str, ack) -> None:
        super().__init__(message)
        self.ack = ack

    @property
    def result_name(self) -> str:
        from protocol.schema import ENUM_BY_NAME
        return ENUM_BY_NAME["Result"].name_of(self.ack.result)


class ParamError(LinkError):
    """A parameter could not be read or set; the message says why."""


class RecordingError(LinkError):
    """A recording file cannot be read or written."""
