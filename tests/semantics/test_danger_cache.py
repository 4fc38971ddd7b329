"""The answer cache checks itself (issue 12): checksum + format version per entry; a truncated,
bit-flipped, edited (5.0, -1, NaN, empty reason) or foreign entry is warned about once, deleted,
asked again and rebuilt; keys include the endpoint; ``refresh`` replaces, never reads."""

from __future__ import annotations

import json
import warnings

import pytest
from danger_helpers import ScriptedEndpoint, fam

from bimnav.semantics import AssessorWarning, assess

FAMS = [fam("Chair"), fam("Grinder")]
ANSWER = json.dumps({"1": {"danger": 0.55, "reason": "It can be moved into the way."},
                     "2": {"danger": 0.95, "reason": "A spinning disc that cuts."}})


def run(ep, **kw):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        out = assess(FAMS, "openai", base_url=ep.base_url, model="scripted-model", retries=0, **kw)
    return {d.family: d for d in out}, [str(w.message) for w in caught if issubclass(w.category, AssessorWarning)]


def entries(folder):
    return sorted((folder / "assess").rglob("*.json"))


def _truncate(p):
    p.write_bytes(p.read_bytes()[:40])


def _bitflip(p):
    b = bytearray(p.read_bytes())
    i = b.index(b'"danger": ') + len('"danger": ')
    b[i] ^= 0x01  # '0' -> '1': still valid JSON, wrong checksum
    p.write_bytes(bytes(b))


def _edit(value):
    def edit(p):
        e = json.loads(p.read_text())
        e["payload"]["danger"] = value
        e["checksum"] = __import__("bimnav.semantics.cache", fromlist=["x"])._checksum(e["payload"])
        p.write_text(json.dumps(e, allow_nan=True))
    return edit


def _empty_reason(p):
    from bimnav.semantics.cache import _checksum

    e = json.loads(p.read_text())
    e["payload"]["reason"] = ""
    e["checksum"] = _checksum(e["payload"])
    p.write_text(json.dumps(e))


def _old_format(p):
    p.write_text(json.dumps({"danger": 0.3, "reason": "from version 1", "raw": None}))


def _binary(p):
    p.write_bytes(b"\xff\xfe\x00garbage")


@pytest.mark.parametrize("corrupt", [_truncate, _bitflip, _edit(5.0), _edit(-1), _edit(float("nan")), _empty_reason,
                                     _old_format, _binary],
                         ids=["truncated", "bit-flip", "5.0", "-1", "nan", "empty-reason", "old-format", "binary"])
def test_bad_entry_is_warned_once_deleted_and_rebuilt(private_cache, corrupt):
    with ScriptedEndpoint([ANSWER]) as ep:
        _, warns = run(ep)
        assert len(ep.requests) == 1 and not warns
        paths = entries(private_cache)
        assert len(paths) == 2
        for p in paths:
            corrupt(p)
        second, warns = run(ep)
        assert len(ep.requests) == 2  # asked again
        assert len([w for w in warns if "bad answer-cache entry" in w]) == 1  # one warning for both entries
        assert {k: v.danger for k, v in second.items()} == {"Chair": 0.55, "Grinder": 0.95}
        assert not any(v.cached for v in second.values())
        third, warns = run(ep)  # rebuilt: read back without a warning or a request
        assert len(ep.requests) == 2 and not warns and all(v.cached for v in third.values())


def test_refresh_replaces_without_reading(private_cache):
    with ScriptedEndpoint([ANSWER]) as ep:
        run(ep)
        for p in entries(private_cache):
            _truncate(p)
        _, warns = run(ep, refresh=True)
        assert len(ep.requests) == 2 and not warns  # the bad entries were never read
        again, warns = run(ep)
        assert len(ep.requests) == 2 and not warns and all(v.cached for v in again.values())


def test_cache_key_includes_the_endpoint(private_cache):
    # issue 15: a dead endpoint answered old answers labelled as fresh
    with ScriptedEndpoint([ANSWER]) as a, ScriptedEndpoint([ANSWER.replace("0.55", "0.45")]) as b:
        run(a)
        d, _ = run(b)
        assert len(b.requests) == 1 and not d["Chair"].cached and d["Chair"].danger == 0.45
        d, _ = run(a)
        assert len(a.requests) == 1 and d["Chair"].cached and d["Chair"].danger == 0.55
