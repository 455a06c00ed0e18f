"""The middleware's shortcuts (app/middleware.py) give what the general paths give: the
access-log line handed straight to the batching handler is what the logging machinery would
have written, and only taken so when nothing else would see the record (app/logqueue.py); the
security headers of the usual JSON answer are those the general loop adds."""

from __future__ import annotations

import io
import logging
from collections.abc import Iterator

import pytest

from app import middleware
from app.logqueue import BatchingHandler, sole_batching_handler


@pytest.fixture
def logger() -> Iterator[logging.Logger]:
    parent = logging.getLogger("aman-test-direct")
    child = logging.getLogger("aman-test-direct.access")
    parent.propagate = False  # the test's own chain, not the root's handlers
    parent.setLevel(logging.INFO)
    yield child
    for lg in (parent, child):
        for h in list(lg.handlers):
            lg.removeHandler(h)
            h.close()
        lg.filters.clear()
    parent.propagate = True
    parent.setLevel(logging.NOTSET)


def _alone(logger: logging.Logger) -> None:
    """No handler on the test's loggers (pytest's capture handlers, where it adds them)."""
    for lg in (logger, logger.parent):
        assert lg is not None
        lg.handlers = [h for h in lg.handlers if isinstance(h, BatchingHandler)]


def _batching(plain: bool = True) -> tuple[BatchingHandler, io.StringIO]:
    out = io.StringIO()
    h = BatchingHandler(out, interval_s=3600)
    h.setFormatter(logging.Formatter("%(message)s" if plain else "%(levelname)s %(message)s"))
    return h, out


def test_the_direct_line_is_the_record_s_line(logger: logging.Logger) -> None:
    h, out = _batching()
    _alone(logger)
    logger.parent.addHandler(h)  # type: ignore[union-attr]
    assert sole_batching_handler(logger, logging.INFO) is h
    line = {"event": "request", "path": "/x", "status": 200}
    old, middleware.log = middleware.log, logger
    try:
        middleware._log_request(line)  # straight to the handler
        logger.handlers.append(logging.NullHandler())  # now another handler: a record
        assert sole_batching_handler(logger, logging.INFO) is None
        middleware._log_request(line)
    finally:
        middleware.log = old
    h.flush()
    direct, recorded = out.getvalue().splitlines()
    assert direct == recorded == '{"event":"request","path":"/x","status":200}'


def test_anything_else_on_the_way_takes_the_record(logger: logging.Logger) -> None:
    _alone(logger)
    assert sole_batching_handler(logger, logging.INFO) is None  # no handler at all
    h, _ = _batching(plain=False)
    logger.addHandler(h)
    assert sole_batching_handler(logger, logging.INFO) is None  # another format
    logger.removeHandler(h)
    h, _ = _batching()
    logger.addHandler(h)
    assert sole_batching_handler(logger, logging.INFO) is h
    logger.addFilter(lambda r: True)
    assert sole_batching_handler(logger, logging.INFO) is None  # a filter
    logger.filters.clear()
    h.setLevel(logging.WARNING)
    assert sole_batching_handler(logger, logging.INFO) is None  # the handler's level
    h.setLevel(logging.NOTSET)
    h2, _ = _batching()
    logger.parent.addHandler(h2)  # type: ignore[union-attr]
    assert sole_batching_handler(logger, logging.INFO) is None  # two handlers


def test_the_usual_json_answer_gets_the_general_loop_s_headers() -> None:
    usual = [(b"content-length", b"12"), (b"content-type", b"application/json")]
    fast = middleware.security_headers(list(usual))
    general = middleware.security_headers([*usual, (b"x-other", b"1")])  # not the usual form
    general.remove((b"x-other", b"1"))
    assert fast == general
    assert (b"content-security-policy", middleware.API_CSP.encode()) in fast
