"""Identifier types of the HTTP boundary: what each may contain, and why.

Every identifier is a pattern of printable ASCII letters, digits and at most ``. _ -``: NUL,
CR/LF, spaces, quotes, right-to-left marks and other invisible characters are refused with a
422 naming the field and the character (:func:`bad_character`), never stored. The patterns
also appear in the OpenAPI document, so clients (and schemathesis) see them.

- Callsign (aircraft identification): ICAO Doc 4444 (PANS-ATM) Appendix 2, item 7, "not
  exceeding 7 alphanumeric characters and without hyphens or symbols": the operator's
  three-letter ICAO designator and the flight number (SAS123), or the registration (SEDUX).
  Feeds carry it in the 8-character Mode S aircraft-identification field (ICAO Annex 10 Vol.
  IV §3.1.2.9), so up to 8 are accepted: a report the transponder sent is never refused.
  Letters are upper case, as transmitted. At least 2 (the shortest registrations, e.g. N1).
- Airport: ICAO location indicator (ICAO Doc 7910), four letters; lower case is accepted and
  stored upper case.
- Runway: ICAO Annex 14 Vol. I §5.2.2: two digits 01-36 (the magnetic heading in tens of
  degrees, a leading zero below 10) and, for parallel runways, L, C or R.
- Aircraft type: ICAO Doc 8643 type designator, 2-4 letters or digits (A320, B77W, C17);
  lower case is accepted and stored upper case.
- Fix names: ICAO five-letter name-codes (Annex 11 App. 2), navaid identifiers (2-3 letters)
  and local names of an airport configuration (ENTRY-SW, FAF03): letters, digits, ``_ -``.
- Ids the service or a client makes (libraries, paths, forecasts, track sets, jobs, member
  flights): letters, digits, ``. _ -``, up to 64 (the store's key length).
"""

from __future__ import annotations

import unicodedata
from typing import Annotated

from pydantic import AfterValidator, Field, StringConstraints
from pydantic_core import PydanticCustomError

CALLSIGN_PATTERN = r"^[A-Z0-9]{2,8}$"
ICAO_PATTERN = r"^[A-Za-z]{4}$"
RUNWAY_PATTERN = r"^(0[1-9]|[12][0-9]|3[0-6])[LCR]?$"
AIRCRAFT_TYPE_PATTERN = r"^[A-Za-z0-9]{2,4}$"
FIX_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9_-]{0,31}$"
ID_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$"
WAKE_PATTERN = r"^[A-Z]{1,2}$"
LABEL_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9 ._:+/()-]{0,63}$"

#: What each pattern means, in words (the 422 message of a value that does not match it).
PATTERN_HELP: dict[str, str] = {
    CALLSIGN_PATTERN: "a callsign is 2 to 8 upper-case letters or digits (ICAO aircraft "
    "identification, e.g. SAS123)",
    ICAO_PATTERN: "an ICAO airport code is 4 letters (e.g. ESGG)",
    RUNWAY_PATTERN: "a runway is 01 to 36, optionally followed by L, C or R (e.g. 03, 21L)",
    AIRCRAFT_TYPE_PATTERN: "an ICAO aircraft type designator is 2 to 4 letters or digits "
    "(e.g. A320)",
    FIX_PATTERN: "a fix name is 1 to 32 letters, digits, '_' or '-', starting with a letter or "
    "digit (e.g. ENTRY-SW)",
    ID_PATTERN: "an id is 1 to 64 letters, digits, '.', '_' or '-', starting with a letter or "
    "digit",
    WAKE_PATTERN: "a wake category is 1 or 2 upper-case letters (ICAO J/H/M/L, RECAT-EU A-F)",
    LABEL_PATTERN: "a name is 1 to 64 letters, digits, spaces or . _ : + / ( ) -, starting "
    "with a letter or digit",
}


def bad_character(value: str) -> str | None:
    """A description of the first character of ``value`` no identifier may hold (control,
    invisible or bidirectional-format characters, spaces, quotes), or None."""
    for i, ch in enumerate(value):
        cat = unicodedata.category(ch)
        if ch == " ":
            what = "a space"
        elif ch in "\"'`":
            what = "a quote"
        elif cat.startswith(("C", "Z")):  # control, format (RTL marks), separators
            name = unicodedata.name(ch, "") or "control character"
            what = f"U+{ord(ch):04X} ({name.lower()})"
        elif ord(ch) > 127:
            what = f"the non-ASCII character U+{ord(ch):04X}"
        else:
            continue
        return f"contains {what} at position {i}"
    return None


def _upper(v: str) -> str:
    return v.upper()


def _visible(v: str) -> str:
    # free text may hold spaces and any letter, never control or invisible characters
    for i, ch in enumerate(v):
        if unicodedata.category(ch) in ("Cc", "Cf", "Cs", "Co", "Cn", "Zl", "Zp"):
            name = (unicodedata.name(ch, "") or "control character").lower()
            raise PydanticCustomError(
                "invisible_character",
                "contains U+{code} ({name}) at position {pos}: only visible characters are allowed",
                {"code": f"{ord(ch):04X}", "name": name, "pos": i},
            )
    return v


Callsign = Annotated[
    str,
    Field(
        pattern=CALLSIGN_PATTERN,
        description="Aircraft identification: 2-8 upper-case letters or digits (ICAO Doc 4444 "
        "item 7, as the Mode S identification carries it), e.g. SAS123",
        examples=["SAS123"],
    ),
]
IcaoCode = Annotated[
    str,
    Field(pattern=ICAO_PATTERN, description="ICAO airport code, e.g. ESGG", examples=["ESGG"]),
    AfterValidator(_upper),
]
RunwayId = Annotated[
    str,
    Field(
        pattern=RUNWAY_PATTERN,
        description="Runway designator (ICAO Annex 14): 01-36 and optionally L/C/R, e.g. 03",
        examples=["03"],
    ),
]
AircraftType = Annotated[
    str,
    Field(
        pattern=AIRCRAFT_TYPE_PATTERN,
        description="ICAO type designator (Doc 8643), e.g. A320",
        examples=["A320"],
    ),
    AfterValidator(_upper),
]
FixName = Annotated[
    str,
    Field(pattern=FIX_PATTERN, description="Fix name, e.g. ENTRY-SW", examples=["ENTRY-SW"]),
]
ResourceId = Annotated[
    str,
    Field(
        pattern=ID_PATTERN,
        description="Id: letters, digits, '.', '_', '-' (up to 64)",
        examples=["demo-esgg"],
    ),
]
WakeCategory = Annotated[
    str,
    Field(pattern=WAKE_PATTERN, description="ICAO J/H/M/L or RECAT-EU A..F", examples=["M"]),
]
Label = Annotated[
    str, Field(pattern=LABEL_PATTERN, description="A short name (letters, digits, spaces)")
]

#: A member flight of a learnt path (``icao24-callsign`` as the track file spells it).
MemberId = Annotated[
    str,
    Field(min_length=1, max_length=64, description="Flight id of the track set"),
    AfterValidator(_visible),
]

# Path and query parameters: the same rules (a 422 naming the parameter, never a 500 from the
# store). StringConstraints, not Path()/Query(): FastAPI sets the alias of a parameter's
# FieldInfo, and one FieldInfo shared by the parameters of many routes then carries another
# route's alias (pydantic warns: "'alias' ... has no effect").
CallsignPath = Annotated[str, StringConstraints(pattern=CALLSIGN_PATTERN)]
IcaoPath = Annotated[str, StringConstraints(pattern=ICAO_PATTERN)]
IdPath = Annotated[str, StringConstraints(pattern=ID_PATTERN)]
IcaoQuery = Annotated[str, StringConstraints(pattern=ICAO_PATTERN)] | None
