"""The live write path: every change to an airport's flights or configuration goes through here.

A feed (surveillance batches every few seconds, flight updates from several clients) must never
wait on a database lock held while planning, and must lose nothing. So an update is:

1. **Serialised per airport in the process.** :func:`apply_airport_update` queues the change on
   each airport it touches and takes the airports' in-process locks (sorted, so two changes of
   the same pair cannot deadlock). The thread that gets the locks applies *every* change
   waiting for them (flat combining): a burst of updates is coalesced into one new version,
   and all of them are acknowledged after the one commit that contains them. A change that
   must stand alone (a surveillance batch, an explicit time) gets a batch of its own.
2. **Planned outside the write transaction.** The latest committed state is read (the
   airport's flights and configuration from the per-process cache while its version is still
   the latest), the changes are applied to it in memory - each on its own: one refused (4xx)
   leaves the others - and the new schedule is computed (app/services/live_schedule.py).
3. **One short write transaction**: on PostgreSQL ``pg_advisory_xact_lock`` per airport (so
   replicas serialise), on SQLite ``BEGIN IMMEDIATE`` (WAL, ``busy_timeout``: the single
   writer waits its turn instead of failing). Inside it the version planned from must still
   be the latest and the flights touched must still be where they were; else the transaction
   is dropped and the batch planned again (another process wrote meanwhile). After three such
   retries the batch is planned inside the transaction, so it always makes progress. Versions
   stay consecutive: each is the latest + 1 under the lock.

**Plans follow the STAs.** A new version carries every flight's window, STAs, delay split and
advisory at once; the 4-D plan of a flight is reused while its inputs and STA are unchanged,
but a flight whose STA moved gets ``plan: null`` and a ``plan_note`` starting with
``pending:``: its plan is flown after the commit, outside every lock, by
app/services/pending_plans.py (once the airport's versions come 0.25 s apart, 1 s after the
first at the latest), and GET .../schedule shows it as soon as it is flown; GET
/v1/flights/{callsign}/plan flies it at once. A controller's display needs the new sequence
within a fraction of a second; the trajectories that meet it follow. One new flight on a busy
runway moves twenty STAs, and flying twenty plans (~10 ms each) before answering is what made
writers queue for seconds. The next version stores the plans flown meanwhile.

A single update re-computes only what it changed: the windows of the flights whose records
changed (app/services/flight_windows.WindowMemo), the schedule (milliseconds), and the
entries whose inputs or times moved; the rest is carried over from the previous version.
"""

from __future__ import annotations

import threading
import zlib
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

from sqlalchemy import Connection, bindparam, delete, insert, select, text, update
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from app.deps import AppState
from app.errors import AppError, Conflict, status_for
from app.schemas.schedule import AirportIn
from app.services import pending_plans, schedule_store
from app.services.live_schedule import compute_schedule
from app.store.models import Airport, Flight, ScheduleVersion
from app.timing import phase

MAX_BATCH = 64  # changes coalesced into one version at most (bounds one batch's latency)
OPTIMISTIC_TRIES = 3  # plans that another process's commit made stale before locking first
REHOMES = 3  # times a change is queued again on an airport its flight turned out to be at
_PG_NAMESPACE = 0x414D414E  # "AMAN": the advisory locks' first key (the second: the airport)
_HUB = "airport_updates.hub"
_FLIGHTS = "airport_updates.flights"  # state.caches: {icao: (version, config, {cs: record})}


# ---------------------------------------------------------------------------- changes


@dataclass
class AirportDraft:
    """One airport's committed state, being changed in memory by a batch."""

    icao: str
    config: dict[str, Any] | None  # stored configuration (JSON), None: no such airport
    flights: dict[str, dict[str, Any]]  # callsign -> stored record
    version: int | None  # the latest version, planned from
    document: dict[str, Any] | None  # its document
    changed: bool = False  # store a new version
    new: tuple[int, dict[str, Any]] | None = None  # (version, document) computed
    config_changed: bool = False
    now: float | None = None  # the freeze horizon's "now" [POSIX s], else the clock's

    def airport(self) -> AirportIn:
        """The configuration as the schema (the caller checked that there is one)."""
        assert self.config is not None
        return AirportIn.model_validate(self.config)


@dataclass
class Draft:
    """What a batch changes: the airports it holds and the flights it moves between them."""

    airports: dict[str, AirportDraft]
    base: dict[str, str | None]  # callsign -> airport it was at when read (None: absent)
    placement: dict[str, str | None] = field(default_factory=dict)  # ... after the changes
    # extra statements of the write transaction (after flights, before versions), checks that
    # the state read is still current (inside it), and what to do once it committed
    writes: list[Callable[[Session], None]] = field(default_factory=list)
    checks: list[Callable[[Session], bool]] = field(default_factory=list)
    after_commit: list[Callable[[], None]] = field(default_factory=list)

    def airport(self, code: str) -> AirportDraft:
        """The batch's draft of ``code``; one the batch does not hold (its flight is at
        another airport than the change was queued for) sends the change back to be queued
        on that airport too."""
        try:
            return self.airports[code]
        except KeyError:
            raise _Rehome(frozenset({code})) from None

    def where(self, callsign: str) -> str | None:
        """The airport of the flight now (None: no such flight)."""
        if callsign in self.placement:
            return self.placement[callsign]
        if callsign not in self.base:
            held = [c for c, ad in self.airports.items() if callsign in ad.flights]
            if not held:  # it may be at an airport the batch does not hold: a change's bug
                raise KeyError(f"{callsign} was not read for this batch")
            self.base[callsign] = held[0]
        return self.base[callsign]

    def flight(self, callsign: str) -> dict[str, Any] | None:
        """The flight's record now, if it exists."""
        code = self.where(callsign)
        return None if code is None else self.airport(code).flights.get(callsign)

    def put_flight(self, callsign: str, code: str, data: dict[str, Any]) -> str | None:
        """Store the flight at ``code``; the airport it left, if it moved (both change)."""
        old = self.where(callsign)
        if old is not None and old != code:
            left = self.airport(old)
            left.flights.pop(callsign, None)
            left.changed = left.changed or left.config is not None
        target = self.airport(code)
        target.flights[callsign] = data
        target.changed = True
        self.placement[callsign] = code
        return old if old != code else None

    def delete_flight(self, callsign: str) -> str | None:
        """Remove the flight; its airport (None if it did not exist)."""
        code = self.where(callsign)
        if code is None:
            return None
        ad = self.airport(code)
        ad.flights.pop(callsign, None)
        ad.changed = ad.changed or ad.config is not None
        self.placement[callsign] = None
        return code


class Change(ABC):
    """One update of one or more airports, applied to a :class:`Draft` in memory.

    ``airports`` are those it may change (a flight's target and the airport it is at),
    ``callsigns`` the flights whose placement it reads. ``alone``: never coalesced (it brings
    its own "now", or its own reads that a batch must not share).
    """

    airports: frozenset[str]
    callsigns: frozenset[str] = frozenset()
    alone: bool = False

    @abstractmethod
    def apply(self, ctx: Context, draft: Draft) -> Any:
        """Change ``draft`` (raise a domain error to refuse); returns the change's result."""


@dataclass(frozen=True)
class Context:
    """What a change may read while it is applied: a session on the committed state."""

    session: Session
    state: AppState


@dataclass(frozen=True)
class Outcome:
    """A committed change: its result and each of its airports' version after it."""

    result: Any
    versions: dict[str, int | None]


# ---------------------------------------------------------------------------- the queue


class _Ticket:
    def __init__(self, change: Change) -> None:
        self.change = change
        self.done = False
        self.result: Any = None
        self.error: BaseException | None = None
        self.versions: dict[str, int | None] = {}

    def outcome(self) -> Outcome:
        if self.error is not None:
            raise self.error
        return Outcome(self.result, self.versions)


class _Queue:
    def __init__(self) -> None:
        self.lock = threading.Lock()  # held while a batch of this airport is planned/written
        self.pending: list[_Ticket] = []


class _Hub:
    """The per-process queues of the airports."""

    def __init__(self) -> None:
        self._mutex = threading.Lock()
        self._queues: dict[str, _Queue] = {}

    def queue(self, code: str) -> _Queue:
        with self._mutex:
            q = self._queues.get(code)
            if q is None:
                q = self._queues[code] = _Queue()
            return q

    def enqueue(self, ticket: _Ticket, codes: Iterable[str]) -> None:
        with self._mutex:
            for c in codes:
                self._queues.setdefault(c, _Queue()).pending.append(ticket)

    def take(self, codes: list[str], own: _Ticket) -> list[_Ticket]:
        """The waiting tickets the holder of ``codes`` runs: FIFO, those whose airports it
        holds, ``own`` always; a change that must stand alone only by itself."""
        held = set(codes)
        with self._mutex:
            waiting: list[_Ticket] = []
            for c in codes:
                for t in self._queues[c].pending:
                    if t not in waiting and not t.done and t.change.airports <= held:
                        waiting.append(t)
            if own.change.alone:
                batch = [own]
            else:
                batch = [own]
                for t in waiting:
                    if len(batch) >= MAX_BATCH:
                        break
                    if t is not own and not t.change.alone:
                        batch.append(t)
            for t in batch:
                for c in t.change.airports:
                    q = self._queues[c]
                    q.pending = [p for p in q.pending if p is not t]
            return batch

    def busy(self, code: str) -> bool:
        """Whether a change of ``code`` is waiting or being applied in this process."""
        with self._mutex:
            q = self._queues.get(code)
        return q is not None and (q.lock.locked() or bool(q.pending))


def _hub(state: AppState) -> _Hub:
    hub = state.caches.get(_HUB)
    if hub is None:
        hub = state.caches.setdefault(_HUB, _Hub())
    assert isinstance(hub, _Hub)
    return hub


def writers_busy(state: AppState, icao: str) -> bool:
    """Whether this process is applying or about to apply a change of ``icao``."""
    return _hub(state).busy(icao)


def apply_airport_update(state: AppState, change: Change) -> Outcome:
    """Apply ``change`` (see the module doc): returns once the version containing it is
    committed; raises the change's own error (a refused change) or the batch's."""
    for _ in range(REHOMES):
        try:
            with phase("update"):  # all of it (the phases below are parts of it)
                return _apply_once(state, change)
        except _Rehome as exc:  # its flight is (now) elsewhere too: hold that airport as well
            change.airports = change.airports | exc.airports
    raise Conflict("the flight is being moved between airports concurrently; retry")


def cached_airport_of(state: AppState, callsign: str) -> str | None:
    """The airport this process last committed or read the flight at (None: none known)."""
    for code, (_, _, flights) in list(state.caches.get(_FLIGHTS, {}).items()):
        if callsign in flights:
            return str(code)
    return None


def _apply_once(state: AppState, change: Change) -> Outcome:
    hub = _hub(state)
    ticket = _Ticket(change)
    codes = sorted(change.airports)
    hub.enqueue(ticket, codes)
    queues = [hub.queue(c) for c in codes]
    with phase("queue"):  # another change of the airport being applied in this process
        for q in queues:
            q.lock.acquire()
    try:
        if not ticket.done:
            _run(state, hub.take(codes, ticket), codes)
    finally:
        for q in reversed(queues):
            q.lock.release()
    return ticket.outcome()


# ---------------------------------------------------------------------------- one batch


class _Stale(Exception):
    """Another process committed to an airport of the batch since it was read."""


class _Rehome(Exception):
    """The change touches ``airports`` its batch does not hold."""

    def __init__(self, airports: frozenset[str]) -> None:
        super().__init__(sorted(airports))
        self.airports = airports


def _expected(exc: BaseException) -> bool:
    """A refusal of the change itself (4xx), not a failure of the service."""
    return isinstance(exc, AppError) or (isinstance(exc, Exception) and status_for(exc) is not None)


def _run(state: AppState, batch: list[_Ticket], codes: list[str]) -> None:
    """Apply, plan and commit ``batch``; every ticket is done afterwards."""
    try:
        _commit_batch(state, batch, codes)
    except Exception as exc:
        if len(batch) > 1:
            for t in batch:  # isolate the change that breaks the batch
                if not t.done:
                    _run(state, [t], codes)
            return
        t = batch[0]
        t.error, t.done = exc, True


def _commit_batch(state: AppState, batch: list[_Ticket], codes: list[str]) -> None:
    for attempt in range(OPTIMISTIC_TRIES + 1):
        lock_first = attempt == OPTIMISTIC_TRIES
        with state.sessions() as session:
            try:
                if lock_first:
                    with phase("begin"):
                        _lock(session, codes)
                draft, results, errors = _plan(state, session, batch, codes)
                if not lock_first:
                    with phase("begin"):  # the database's write lock
                        session.rollback()  # end the read transaction; the write one starts
                        _lock(session, codes)
                    with phase("check"):
                        if not _current(session, draft):
                            raise _Stale
                with phase("write"):
                    stored = _write(session, state, draft)
                with phase("commit"):
                    session.commit()
            except (_Stale, IntegrityError):
                session.rollback()
                if lock_first:
                    raise
                continue
        with phase("after"):
            _committed(state, draft, stored)
        for t in batch:
            t.versions = {
                c: (stored[c][0] if c in stored else draft.airports[c].version)
                for c in t.change.airports
                if c in draft.airports
            }
            t.result, t.error, t.done = results.get(id(t)), errors.get(id(t)), True
        return


def _plan(
    state: AppState, session: Session, batch: list[_Ticket], codes: list[str]
) -> tuple[Draft, dict[int, Any], dict[int, BaseException]]:
    """Read the committed state, apply the changes (each alone may be refused), and compute
    the new version of every airport that changed."""
    callsigns = set().union(*(t.change.callsigns for t in batch))
    with phase("load"):
        draft = _load(state, session, codes, callsigns)
    ctx = Context(session, state)
    results: dict[int, Any] = {}
    errors: dict[int, BaseException] = {}
    for t in batch:
        saved = _checkpoint(draft)
        try:
            with phase("apply"):
                results[id(t)] = t.change.apply(ctx, draft)
        except Exception as exc:
            if not (_expected(exc) or isinstance(exc, _Rehome)):
                raise
            _restore(draft, saved)
            errors[id(t)] = exc
    for ad in draft.airports.values():
        if ad.changed and ad.config is not None:
            last = None if ad.version is None else (ad.version, ad.document or {})
            with phase("schedule"):
                ad.new = compute_schedule(
                    session,
                    state,
                    ad.icao,
                    ad.airport(),
                    sorted(ad.flights.items()),
                    last,
                    now=ad.now,
                )
    return draft, results, errors


def _checkpoint(draft: Draft) -> tuple[Any, ...]:
    airports = {
        c: (ad.config, dict(ad.flights), ad.changed, ad.config_changed, ad.now)
        for c, ad in draft.airports.items()
    }
    return (
        airports,
        dict(draft.placement),
        len(draft.writes),
        len(draft.checks),
        len(draft.after_commit),
    )


def _restore(draft: Draft, saved: tuple[Any, ...]) -> None:
    airports, placement, n_writes, n_checks, n_after = saved
    for c, (config, flights, changed, config_changed, now) in airports.items():
        ad = draft.airports[c]
        ad.config, ad.flights, ad.changed, ad.config_changed, ad.now = (
            config,
            flights,
            changed,
            config_changed,
            now,
        )
    draft.placement = placement
    del draft.writes[n_writes:], draft.checks[n_checks:], draft.after_commit[n_after:]


# The write path's statements, built once: building a statement costs more than running it
# (SQLite answers these in ~10 us), and they run on the session's connection, without the ORM.
_CONFIG = select(Airport.config).where(Airport.icao == bindparam("b_icao"))
_AIRPORT_EXISTS = select(Airport.icao).where(Airport.icao == bindparam("b_icao"))
_FLIGHTS_OF = select(Flight.callsign, Flight.data).where(Flight.airport_icao == bindparam("b_icao"))
_PLACED = select(Flight.callsign, Flight.airport_icao).where(
    Flight.callsign.in_(bindparam("b_callsigns", expanding=True))
)
_INSERT_AIRPORT = insert(Airport)
_UPDATE_AIRPORT = update(Airport).where(Airport.icao == bindparam("b_icao"))
_INSERT_FLIGHT = insert(Flight)
_UPDATE_FLIGHT = update(Flight).where(Flight.callsign == bindparam("b_callsign"))
_DELETE_FLIGHT = delete(Flight).where(Flight.callsign == bindparam("b_callsign"))
_INSERT_VERSION = insert(ScheduleVersion)
_PRUNE = delete(ScheduleVersion).where(
    ScheduleVersion.airport_icao == bindparam("b_icao"),
    ScheduleVersion.version <= bindparam("b_oldest"),
)
_PG_LOCK = text("SELECT pg_advisory_xact_lock(:ns, :key)")
_BEGIN_IMMEDIATE = text("BEGIN IMMEDIATE")


def _placed(conn: Connection, callsigns: Iterable[str]) -> dict[str, str]:
    """{callsign: airport} of the stored flights among ``callsigns``."""
    rows = conn.execute(_PLACED, {"b_callsigns": list(callsigns)}).all()
    return {cs: code for cs, code in rows}


def _load(state: AppState, session: Session, codes: list[str], callsigns: set[str]) -> Draft:
    """The committed state of the airports (head version read first: see :func:`_current`)."""
    cache = state.caches.setdefault(_FLIGHTS, {})
    conn = session.connection()
    airports = {}
    for code in codes:
        head = schedule_store.head_version(session, code)
        cached = cache.get(code)
        if head is not None and cached is not None and cached[0] == head:
            config, flights = cached[1], dict(cached[2])
        else:
            config = conn.execute(_CONFIG, {"b_icao": code}).scalar()
            rows = conn.execute(_FLIGHTS_OF, {"b_icao": code}).all()
            flights = {cs: data for cs, data in rows}
        last = None if head is None else schedule_store.last_document(session, state, code, head)
        version, doc = (last[0], last[1]) if last is not None else (None, None)
        airports[code] = AirportDraft(code, config, flights, version, doc)
    base: dict[str, str | None] = dict.fromkeys(callsigns)
    if callsigns:
        base.update(_placed(conn, callsigns))
    draft = Draft(airports, base)
    for cs, at in base.items():  # a flight of a held airport is read with it
        if at is not None and at in airports and cs not in airports[at].flights:
            raise _Stale
    return draft


def _lock(session: Session, codes: list[str]) -> None:
    """Start the write transaction holding the airports (see the module doc, 3)."""
    conn = session.connection()
    if conn.dialect.name == "sqlite":
        # pysqlite opens its transaction at the first write; take the write lock now (waiting
        # busy_timeout), so that the checks below and the writes see one state.
        conn.execute(_BEGIN_IMMEDIATE)
        return
    for code in codes:  # sorted: two batches of the same airports cannot deadlock
        conn.execute(_PG_LOCK, {"ns": _PG_NAMESPACE, "key": _lock_key(code)})


def _lock_key(code: str) -> int:
    """A 32-bit key per airport: its four ASCII characters, else their CRC-32."""
    raw = code.encode()
    if len(raw) == 4 and raw.isascii():
        return int.from_bytes(raw, "big")
    return zlib.crc32(raw) & 0x7FFFFFFF


def _current(session: Session, draft: Draft) -> bool:
    """Whether what the batch was planned from is still the committed state."""
    for code, ad in draft.airports.items():
        if schedule_store.head_version(session, code) != ad.version:
            return False
    touched = [cs for cs in draft.placement if cs in draft.base]
    if touched:
        now = _placed(session.connection(), touched)
        if any(now.get(cs) != draft.base[cs] for cs in touched):
            return False
    return all(check(session) for check in draft.checks)


def _write(
    session: Session, state: AppState, draft: Draft
) -> dict[str, tuple[int, dict[str, Any]]]:
    """The batch's statements (inside the write transaction); the versions stored."""
    conn = session.connection()
    for code, ad in draft.airports.items():
        if ad.config_changed and ad.config is not None:
            if conn.execute(_AIRPORT_EXISTS, {"b_icao": code}).scalar() is None:
                conn.execute(_INSERT_AIRPORT, {"icao": code, "config": ad.config})
            else:
                conn.execute(_UPDATE_AIRPORT, {"b_icao": code, "config": ad.config})
    # one executemany per kind of statement: a surveillance batch moves every flight
    deletes, inserts, updates = [], [], []
    for cs, to in draft.placement.items():
        before = draft.base.get(cs)
        if to is None:
            if before is not None:
                deletes.append({"b_callsign": cs})
            continue
        row = {"airport_icao": to, "data": draft.airports[to].flights[cs]}
        if before is None:
            inserts.append({"callsign": cs, **row})
        else:
            updates.append({"b_callsign": cs, **row})
    for statement, rows in ((_DELETE_FLIGHT, deletes), (_INSERT_FLIGHT, inserts)):
        if rows:
            conn.execute(statement, rows)
    if updates:
        conn.execute(_UPDATE_FLIGHT, updates)
    for write in draft.writes:
        write(session)
    stored: dict[str, tuple[int, dict[str, Any]]] = {}
    kept = state.settings.schedule_versions_kept
    for code, ad in draft.airports.items():
        if ad.new is not None:
            version, doc = ad.new
            conn.execute(
                _INSERT_VERSION, {"airport_icao": code, "version": version, "document": doc}
            )
            if version > kept:
                conn.execute(_PRUNE, {"b_icao": code, "b_oldest": version - kept})
            stored[code] = (version, doc)
    return stored


def _committed(
    state: AppState, draft: Draft, stored: dict[str, tuple[int, dict[str, Any]]]
) -> None:
    """Remember the committed state (the next batch reads nothing back) and start flying
    the plans the new versions left pending."""
    schedule_store.remember(state, [(c, v, d) for c, (v, d) in stored.items()])
    cache = state.caches.setdefault(_FLIGHTS, {})
    for code, (version, _) in stored.items():
        ad = draft.airports[code]
        cache[code] = (version, ad.config, dict(ad.flights))
    for hook in draft.after_commit:
        hook()
    for code, (_, doc) in stored.items():
        if pending_plans.has_pending(doc):
            pending_plans.request(state, code)
