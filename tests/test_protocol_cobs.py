"""Our COBS against its definition: round trips, no zeros, the block rules, and bad input."""
from __future__ import annotations

import pytest
from hypothesis import given, strategies as st

from protocol import cobs


@given(st.binary(max_size=1200))
def test_round_trip_without_zeros(data):
    encoded = cobs.encode(data)
    assert 0 not in encoded
    assert cobs.decode(encoded) == data
    assert len(encoded) <= len(data) + 1 + len(data) // 254


def test_known_encodings():
    assert cobs.encode(b"") == b"\x01"
    assert cobs.encode(b"\x00") == b"\x01\x01"
    assert cobs.encode(b"\x11\x22\x00\x33") == b"\x03\x11\x22\x02\x33"
    block = bytes(range(1, 255))                      # 254 bytes, no zero
    assert cobs.encode(block) == b"\xff" + block
    assert cobs.encode(block + b"\x00") == b"\xff" + block + b"\x01\x01"


@pytest.mark.parametrize("bad, where", [(b"\x05\x01\x02", "past the end"),
                                        (b"\x02\x00", "zero byte"), (b"\x00", "zero byte")])
def test_bad_input_says_what_and_where(bad, where):
    with pytest.raises(cobs.CobsError, match=where):
        cobs.decode(bad)
