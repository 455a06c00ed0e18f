"""``aman replay`` plumbing: options, instants, and a refusal that names its reason."""

from __future__ import annotations

import pytest

from app.cli import build_parser, main
from app.commands.replay import _instant


def test_options_parse_to_si_and_posix():
    args = build_parser().parse_args(
        [
            "replay",
            "t.csv",
            "--airport",
            "esgg",
            "--from",
            "2019-04-10T07:00:00Z",
            "--to",
            "2019-04-10T08:00",
            "--speed",
            "120",
            "--tma-radius-nm",
            "25",
        ]
    )
    assert args.start == 1554879600.0 and args.end == 1554883200.0  # no offset: UTC
    assert args.speed == 120.0 and args.tma_radius_nm == 25.0 and args.period == 5.0
    assert args.func is not None


@pytest.mark.parametrize("bad", [["--from", "yesterday"], ["--speed", "0"], ["--speed", "-3"]])
def test_bad_options_are_refused(bad, capsys):
    with pytest.raises(SystemExit) as exc:
        build_parser().parse_args(["replay", "t.csv", "--airport", "ESGG", *bad])
    assert exc.value.code == 2
    assert "error" in capsys.readouterr().err


def test_missing_track_file_exits_2_with_the_reason(tmp_path, capsys):
    code = main(
        ["replay", str(tmp_path / "none.csv"), "--airport", "ESGG", "--data-dir", str(tmp_path)]
    )
    assert code == 2
    assert "none.csv" in capsys.readouterr().err


def test_instant_reads_offsets():
    assert _instant("2019-04-10T09:00:00+02:00") == _instant("2019-04-10T07:00:00Z")
