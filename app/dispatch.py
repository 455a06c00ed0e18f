"""Exact-path dispatch ahead of the application router's walk.

FastAPI's router tries its routes in order, and an included router's ``matches`` walks that
router's own routes: a request to an operation of the last router included tries every
operation ahead of it (a twelfth of the CPU of a 100-point wind query, issue 11, profiled).
Including the hot routers first would reorder the OpenAPI document, whose order is the
routers' order. :func:`install` keeps the order and remembers, for each operation path
without path parameters and each of its methods, the first of the router's routes that
matches it fully; a request for such a path and method goes to that route at once, exactly as
the walk would have sent it (the walk's steps: form limits, the router in the scope, the
route's child scope, telemetry's route, ``handle``). Any other request, and any request after
the routes changed until they are learnt again, takes the walk.

Written here because neither FastAPI nor Starlette offers a lookup by path; the helpers
called are FastAPI's own, from its router's loop.
"""

from __future__ import annotations

import operator
from typing import Any

from fastapi import FastAPI
from starlette.routing import BaseRoute, Host, Match, Mount
from starlette.types import Receive, Scope, Send

try:  # private: the router loop's own helpers, as of FastAPI 0.168 (tests/app/test_dispatch.py)
    from fastapi.routing import _apply_router_form_limits, _IncludedRouter, _update_scope
    from fastapi.telemetry._api import _route_selected
except ImportError:  # another FastAPI, whose loop differs: keep its walk (install does nothing)
    HELPERS = False
else:
    HELPERS = True


def _exact_operations(app: FastAPI) -> set[tuple[str, str]]:
    """(method, path) of every operation whose path has no parameter."""
    found: set[tuple[str, str]] = set()
    for route in app.routes:
        contexts = getattr(route, "effective_route_contexts", None)
        for ctx in contexts() if contexts is not None else [route]:
            path = getattr(ctx, "path_format", None)
            methods = getattr(ctx, "methods", None) or ()
            if isinstance(path, str) and "{" not in path:
                found.update((m, path) for m in methods)
    return found


def install(app: FastAPI) -> None:
    """Route requests for parameterless operation paths to their route directly (see the
    module's docstring). Nothing is done for a router wrapped in its own middleware, nor on
    a FastAPI without the loop helpers this calls."""
    router = app.router
    walk = router.middleware_stack
    # a body limit or middleware of the router's own, or another FastAPI: keep the walk
    if not HELPERS or walk != router.app:
        return
    snapshot: list[BaseRoute] = []
    first: dict[tuple[str, str], BaseRoute] = {}

    def learn() -> None:
        snapshot[:] = router.routes
        first.clear()
        if any(isinstance(r, Host) for r in snapshot):  # a match by header: keep the walk
            return
        for method, path in _exact_operations(app):
            probe: dict[str, Any] = {
                "type": "http", "method": method, "path": path, "root_path": "",
                "headers": [], "query_string": b"",
            }  # fmt: skip
            for route in snapshot:
                if route.matches(probe)[0] == Match.FULL:
                    first[method, path] = route
                    break

    def learnt() -> bool:
        routes = router.routes
        return len(routes) == len(snapshot) and all(map(operator.is_, routes, snapshot))

    async def dispatch(scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http" and not scope.get("root_path"):
            if not learnt():
                learn()
            route = first.get((scope["method"], scope["path"]))
            if route is not None:
                # an included router's match depends on the method and path only, and
                # gives no child scope: it matched when learnt (and walks its routes again
                # in handle)
                child_scope: Scope
                if isinstance(route, _IncludedRouter):
                    match, child_scope = Match.FULL, {}
                else:
                    match, child_scope = route.matches(scope)
                if match == Match.FULL:
                    _apply_router_form_limits(scope, router.form_limits)
                    if "router" not in scope:
                        scope["router"] = router
                    _update_scope(scope, child_scope)
                    _route_selected(
                        scope=scope,
                        path=getattr(route, "path_format", None),
                        mount=isinstance(route, Mount),
                    )
                    await route.handle(scope, receive, send)
                    return
        await walk(scope, receive, send)

    router.middleware_stack = dispatch
