"""Exact-path dispatch ahead of the application router's walk.

FastAPI's router tries its routes in order, and an included router's ``matches`` walks that
router's own routes: a request to an operation of the last router included tries every
operation ahead of it (a twelfth of the CPU of a 100-point wind query, issue 11, profiled).
Including the hot routers first would reorder the OpenAPI document, whose order is the
routers' order. :func:`install` keeps the order and remembers, for each operation path
without path parameters and each of its methods, the first of the router's routes that
matches it fully; a request for such a path and method goes to that route at once, exactly as
the walk would have sent it (the walk's steps: form limits, the router in the scope, the
route's child scope, telemetry's route, ``handle``). When that route is an included router,
the operation's own route within it is remembered too and the included router's walk (as
long again, issue 11) is skipped the same way. Any other request, and any request after the
routes changed (the application's or an included router's) until they are learnt again,
takes the walk.

Written here because neither FastAPI nor Starlette offers a lookup by path; the helpers
called are FastAPI's own, from its router's loop.
"""

from __future__ import annotations

import operator
from typing import Any

from fastapi import FastAPI
from fastapi.routing import APIRoute
from starlette.routing import BaseRoute, Host, Match, Mount
from starlette.types import Receive, Scope, Send

try:  # private: the router loop's own helpers, as of FastAPI 0.168 (tests/app/test_dispatch.py)
    from fastapi.routing import (
        _FASTAPI_EFFECTIVE_ROUTE_CONTEXT_KEY,
        _FASTAPI_INCLUDED_ROUTER_KEY,
        _SCOPE_MISSING,
        _apply_router_form_limits,
        _get_fastapi_scope,
        _IncludedRouter,
        _restore_fastapi_scope_key,
        _update_scope,
    )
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


def _same(routes: list[BaseRoute], learnt: list[BaseRoute]) -> bool:
    """Whether ``routes`` are still the routes ``learnt`` (the same objects in order)."""
    return len(routes) == len(learnt) and all(map(operator.is_, routes, learnt))


def _probe(method: str, path: str) -> dict[str, Any]:
    return {"type": "http", "method": method, "path": path, "root_path": "", "headers": [],
            "query_string": b""}  # fmt: skip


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
    # (method, path) of an operation of an included router: that router, the operation's
    # route, its context in the inclusion (what the included router's walk selects) and the
    # included router's routes as learnt
    inner: dict[tuple[str, str], tuple[Any, APIRoute, Any, list[BaseRoute]]] = {}

    def learn() -> None:
        snapshot[:] = router.routes
        first.clear()
        inner.clear()
        if any(isinstance(r, Host) for r in snapshot):  # a match by header: keep the walk
            return
        for method, path in _exact_operations(app):
            for route in snapshot:
                if route.matches(_probe(method, path))[0] == Match.FULL:
                    first[method, path] = route
                    if isinstance(route, _IncludedRouter):
                        _learn_inner(route, method, path)
                    break

    def _learn_inner(route: Any, method: str, path: str) -> None:
        match, _, leaf, ctx = route._match(_probe(method, path))
        if (
            match == Match.FULL and isinstance(leaf, APIRoute) and ctx is not None
            and ctx.original_route is leaf
        ):  # fmt: skip
            inner[method, path] = (route, leaf, ctx, list(route.original_router.routes))

    def learnt() -> bool:
        return _same(router.routes, snapshot)

    async def handle_inner(
        scope: Scope,
        receive: Receive,
        send: Send,
        inc: Any,
        leaf: APIRoute,
        ctx: Any,
        learnt_routes: list[BaseRoute],
    ) -> bool:
        """What the included router's ``handle`` and its walk do for a request of ``leaf``,
        without the walk over the router's other routes (it would select ``leaf``: checked
        again here by ``leaf.matches``); False (the scope as it was) if ``leaf`` does not
        match after all or the included router's routes changed since."""
        if not _same(inc.original_router.routes, learnt_routes):
            return False
        _apply_router_form_limits(scope, inc.include_context.form_limits)
        fastapi_scope = _get_fastapi_scope(scope)
        before = fastapi_scope.get(_FASTAPI_INCLUDED_ROUTER_KEY, _SCOPE_MISSING)
        fastapi_scope[_FASTAPI_INCLUDED_ROUTER_KEY] = inc
        previous = fastapi_scope.get(_FASTAPI_EFFECTIVE_ROUTE_CONTEXT_KEY, _SCOPE_MISSING)
        fastapi_scope[_FASTAPI_EFFECTIVE_ROUTE_CONTEXT_KEY] = ctx
        try:
            match, child_scope = leaf.matches(scope)
        finally:
            _restore_fastapi_scope_key(scope, _FASTAPI_EFFECTIVE_ROUTE_CONTEXT_KEY, previous)
        if match != Match.FULL:
            _restore_fastapi_scope_key(scope, _FASTAPI_INCLUDED_ROUTER_KEY, before)
            return False
        _update_scope(scope, child_scope)
        starlette_route = getattr(ctx, "starlette_route", None)
        _route_selected(
            scope=scope, path=getattr(starlette_route, "path_format", None) or ctx.path_format
        )
        fastapi_scope[_FASTAPI_EFFECTIVE_ROUTE_CONTEXT_KEY] = ctx
        scope["route"] = leaf
        await leaf.handle(scope, receive, send)
        return True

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
                    leaf = inner.get((scope["method"], scope["path"]))
                    if leaf is not None and await handle_inner(scope, receive, send, *leaf):
                        return
                    await route.handle(scope, receive, send)
                    return
        await walk(scope, receive, send)

    router.middleware_stack = dispatch
