"""Bearer-key authentication with roles (DESIGN.md §3).

- No or malformed ``Authorization`` header, or an unknown key: 401 with ``WWW-Authenticate``.
- A known key whose role is below the route's: 403.
Keys are compared in constant time and never logged or echoed.
"""

from __future__ import annotations

import hashlib
import hmac
from collections.abc import Awaitable, Callable
from dataclasses import dataclass
from typing import Annotated

from fastapi import Depends, Request
from fastapi.security import HTTPAuthorizationCredentials, HTTPBearer

from app.errors import AppError
from app.settings import ROLE_RANK, Role, Settings, get_settings

_bearer = HTTPBearer(auto_error=False, description="API key: `Authorization: Bearer <key>`")


class Unauthorized(AppError):
    """Missing or unknown credentials."""

    status = 401
    headers = {"WWW-Authenticate": 'Bearer realm="aman"'}  # noqa: RUF012


class Forbidden(AppError):
    """Valid credentials without the role the operation needs."""

    status = 403


@dataclass(frozen=True)
class Principal:
    """Who is calling: the role of the presented key (the key itself is not kept)."""

    role: Role
    key_id: str  # a short non-secret fingerprint, safe to log


def role_of_key(presented: str, keys: dict[str, Role]) -> Role | None:
    """The role of the presented key, or None; every key compared, in constant time."""
    found: Role | None = None
    p = presented.encode()
    # Compare against every key so the time taken does not depend on which one matched.
    for key, role in keys.items():
        if hmac.compare_digest(p, key.encode()):
            found = role
    return found


def authenticate(credentials: HTTPAuthorizationCredentials | None, settings: Settings) -> Principal:
    """Resolve the bearer credentials to a principal, or raise 401."""
    if credentials is None or credentials.scheme.lower() != "bearer" or not credentials.credentials:
        raise Unauthorized("missing bearer key: send 'Authorization: Bearer <key>'")
    role = role_of_key(credentials.credentials, settings.keys())
    if role is None:
        raise Unauthorized("unknown API key")

    key_id = hashlib.sha256(credentials.credentials.encode()).hexdigest()[:8]
    return Principal(role=role, key_id=key_id)


def has_role(have: Role, need: Role) -> bool:
    """Whether a key of role ``have`` may call an operation that needs ``need``."""
    return ROLE_RANK[have] >= ROLE_RANK[need]


def _settings(request: Request) -> Settings:
    state = getattr(request.app.state, "aman", None)
    return state.settings if state is not None else get_settings()


def require_role(role: Role) -> Callable[..., Awaitable[Principal]]:
    """A dependency that admits keys of ``role`` or above (401/403 otherwise)."""

    # async: a few microseconds of work, not worth a hop to the thread pool per request
    async def _dep(
        request: Request,
        credentials: Annotated[HTTPAuthorizationCredentials | None, Depends(_bearer)],
    ) -> Principal:
        settings = _settings(request)
        principal = authenticate(credentials, settings)
        if not has_role(principal.role, role):
            raise Forbidden(f"this operation needs the '{role.value}' role")
        request.state.principal = principal
        return principal

    _dep.__name__ = f"require_{role.value}"
    return _dep


async def optional_read_key(
    request: Request,
    credentials: Annotated[HTTPAuthorizationCredentials | None, Depends(_bearer)],
) -> Principal | None:
    """For GETs: open unless ``AMAN_READ_REQUIRES_KEY`` is set, then any valid key."""
    settings = _settings(request)
    if not settings.read_requires_key:
        return None
    return authenticate(credentials, settings)


ViewerDep = Annotated[Principal, Depends(require_role(Role.viewer))]
PlannerDep = Annotated[Principal, Depends(require_role(Role.planner))]
AdminDep = Annotated[Principal, Depends(require_role(Role.admin))]
ReaderDep = Annotated[Principal | None, Depends(optional_read_key)]
