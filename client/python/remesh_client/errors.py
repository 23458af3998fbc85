"""The one exception type of the package, :class:`RemeshError` (also ``remesh_client.RemeshError``)."""
from __future__ import annotations

from typing import Any

import grpc

__all__ = ["RemeshError", "invalid"]


class RemeshError(Exception):
    """A failed call or a refused job.

    Attributes:
        code: the ``grpc.StatusCode`` (INVALID_ARGUMENT for bad bytes or parameters, also
            those this client refuses before sending; FAILED_PRECONDITION, RESOURCE_EXHAUSTED,
            DEADLINE_EXCEEDED, CANCELLED, UNAUTHENTICATED, UNAVAILABLE, INTERNAL, ...).
        message: the server's message, unchanged (it names the OBJ line, the parameter, ...).
        retry_after_ms: the server's ``retry-after-ms`` trailing metadata (0 when absent).
    """

    code: grpc.StatusCode
    message: str
    retry_after_ms: int

    def __init__(self, code: grpc.StatusCode, message: str, retry_after_ms: int = 0) -> None:
        super().__init__(code, message)
        self.code = code
        self.message = message
        self.retry_after_ms = retry_after_ms

    def __str__(self) -> str:
        return f"{self.code.name}: {self.message}"

    @classmethod
    def from_rpc(cls, err: Any) -> RemeshError:
        """The RemeshError of a ``grpc.RpcError`` (code, details, trailing metadata)."""
        code = err.code() if hasattr(err, "code") else grpc.StatusCode.UNKNOWN
        details = (err.details() if hasattr(err, "details") else None) or str(err)
        retry = 0
        try:
            for k, v in err.trailing_metadata() or ():
                if k == "retry-after-ms":
                    retry = int(v)
        except (AttributeError, TypeError, ValueError):
            retry = 0
        return cls(code or grpc.StatusCode.UNKNOWN, details, retry)


def invalid(message: str) -> RemeshError:
    """RemeshError INVALID_ARGUMENT: what the client refuses before sending anything."""
    return RemeshError(grpc.StatusCode.INVALID_ARGUMENT, message)
