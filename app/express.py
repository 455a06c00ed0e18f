"""Express lanes: an operation's plain, successful case answered ahead of the framework.

A 100-point wind query costs a fraction of a millisecond to answer, and the layers between the
service middleware and the route (Starlette's exception middleware, FastAPI's exit stack, the
router, ``request_response``, the ``Request``, the body route, the dependencies, the model,
the ``Response``) cost as much again (issue 11, profiled). An operation may offer an
:class:`Express`: a function that answers the request's body in the operation's plain form —
the form its route would accept and answer with 200 — or returns None. The service
middleware (app/middleware.py) reads such a request's body (JSON, a declared length within
the operation's limit), checks the bearer key's role as the route's dependency would, and
sends the express answer, with the same headers the route's answer gets. Everything else —
no key, a key of too low a role, another content type, a chunked body, a body the express
function declines, an exception in it — goes to the application with the body replayed, and
is answered there as ever (the problem+json answers, the logs and the metrics of the general
path). So the lane changes how fast the plain case is answered, never what is answered
(tests/app/test_express.py compares the two paths answer by answer).

Written here because neither FastAPI nor Starlette offers a route that bypasses its own
request handling; the lane is a plain ASGI step, as the FastAPI documentation's "Advanced
Middleware" describes.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from starlette.types import Message, Receive

from app.auth import has_role, role_of_key
from app.settings import Role, Settings


@dataclass(frozen=True)
class Express:
    """The express lane of operation ``method path``: ``answer(state, body)`` gives the JSON
    bytes of the operation's 200 answer to ``body``, or None (the general path answers).
    ``role``: the role the operation's route requires; ``max_body_bytes``: its body limit."""

    method: str
    path: str
    role: Role
    max_body_bytes: int
    answer: Callable[[Any, bytes], bytes | None]


def lanes(modules: list[Any]) -> dict[tuple[str, str], Express]:
    """The express lanes the route modules declare (their ``EXPRESS`` lists), by (method,
    path)."""
    found: dict[tuple[str, str], Express] = {}
    for module in modules:
        for lane in getattr(module, "EXPRESS", ()):
            found[lane.method, lane.path] = lane
    return found


def admitted(authorization: bytes | None, role: Role, settings: Settings) -> bool:
    """Whether the ``Authorization`` header value presents a known key of ``role`` or above,
    as :func:`app.auth.require_role` decides it (the header read as Starlette reads it,
    Latin-1; :func:`app.auth.role_of_key`, :func:`app.auth.has_role`). Any other header —
    none, another scheme, odd spacing — is not admitted here: the general path answers it (a
    401 or 403, or its own reading of the header)."""
    if authorization is None or authorization[:7] not in (b"Bearer ", b"bearer "):
        return False
    presented = authorization[7:].decode("latin-1")
    if not presented or " " in presented:
        return False
    found = role_of_key(presented, settings.keys())
    return found is not None and has_role(found, role)


async def read_body(receive: Receive, declared: int) -> tuple[bytes | None, list[Message]]:
    """The body of ``declared`` bytes as the server delivers it (None if the client
    disconnected first or the server delivered another length), and the messages read, to
    replay to the general path."""
    messages: list[Message] = []
    chunks: list[bytes] = []
    n = 0
    while True:
        message = await receive()
        messages.append(message)
        if message["type"] != "http.request":
            return None, messages
        chunk = message.get("body", b"")
        n += len(chunk)
        chunks.append(chunk)
        if n > declared:
            return None, messages
        if not message.get("more_body", False):
            break
    if n != declared:
        return None, messages
    return (chunks[0] if len(chunks) == 1 else b"".join(chunks)), messages


def replay(messages: list[Message], receive: Receive) -> Receive:
    """A ``receive`` that gives ``messages`` again, then what ``receive`` gives."""
    pending = list(messages)

    async def again() -> Message:
        if pending:
            return pending.pop(0)
        return await receive()

    return again
