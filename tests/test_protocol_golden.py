"""The golden vectors and SPEC.md's tables are fresh (equal to what the schema generates now), and
each golden frame decodes to its field values and re-encodes to the same bytes."""
from __future__ import annotations

import json
import re
import subprocess
import sys

import pytest

import protocol
from protocol import golden, schema, spec

VECTORS = json.loads(golden.VECTORS_PATH.read_text())["vectors"]
REGENERATE = "stale: run `python -m protocol.generate` and commit the result"


def test_golden_vectors_are_fresh():
    assert golden.VECTORS_PATH.read_text() == golden.render(), \
        f"{golden.VECTORS_PATH.name} is {REGENERATE}"


def test_spec_tables_are_fresh():
    assert not spec.is_stale(), f"the generated tables of {spec.SPEC_PATH.name} are {REGENERATE}"


def test_generate_check_reports_fresh_files():
    done = subprocess.run([sys.executable, "-m", "protocol.generate", "--check"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr


def test_spec_update_refuses_a_missing_block():
    text = spec.SPEC_PATH.read_text().replace("<!-- END GENERATED enums -->", "")
    with pytest.raises(spec.SpecError, match="BEGIN GENERATED enums"):
        spec.update(text)


def test_one_vector_per_message():
    assert [v["name"] for v in VECTORS] == [m.name for m in schema.MESSAGES]


@pytest.mark.parametrize("vector", VECTORS, ids=[v["name"] for v in VECTORS])
def test_vector_decodes_to_its_values_and_re_encodes(vector):
    frame = bytes.fromhex(vector["frame_hex"])
    [packet] = protocol.StreamDecoder().feed(frame)
    assert packet == protocol.decode_frame(frame[1:-1])
    assert packet.seq == vector["seq"] != 0
    message = packet.message
    assert message.TYPE_ID == vector["type"] and message.SCHEMA.name == vector["name"]
    assert {f.name: golden.to_json_value(v) for f, v in zip(message.SCHEMA.fields, message)} \
        == vector["fields"]
    assert message.pack().hex() == vector["payload_hex"]
    values = {}
    for f in message.SCHEMA.fields:
        value = vector["fields"][f.name]
        values[f.name] = bytes.fromhex(value) if f.base_type == "bytes" else \
            tuple(value) if isinstance(value, list) else value
    assert protocol.encode(type(message)(**values), vector["seq"]) == frame


def test_vectors_exercise_signs_fractions_texts_and_zero_bytes():
    values = [v for vector in VECTORS for v in vector["fields"].values()]
    flat = [x for v in values for x in (v if isinstance(v, list) else [v])]
    assert any(isinstance(x, int) and x < 0 for x in flat)
    assert any(isinstance(x, float) and x < 0 and x != int(x) for x in flat)
    assert any(isinstance(x, str) and x and not re.fullmatch(r"[0-9a-f]*", x) for x in flat)
    assert any("00" in bytes.fromhex(v["payload_hex"]).hex(" ").split() for v in VECTORS)


def test_spec_worked_example_is_the_golden_ping():
    ping = next(v for v in VECTORS if v["name"] == "PING")
    spaced = " ".join(f"{b:02X}" for b in bytes.fromhex(ping["frame_hex"]))
    assert f"`{spaced}`" in spec.SPEC_PATH.read_text()
    assert ping["fields"]["nonce"] == 0x9E3A79B4


def test_a_stale_file_is_detected(tmp_path):
    stale = tmp_path / "golden_vectors.json"
    stale.write_text(golden.render().replace('"seq": ', '"seq": 1', 1))
    assert golden.is_stale(stale)
    golden.write(stale)
    assert not golden.is_stale(stale)
    spec_copy = tmp_path / "SPEC.md"
    spec_copy.write_text(spec.SPEC_PATH.read_text().replace("| 0x03 |", "| 0x33 |", 1))
    assert spec.is_stale(spec_copy)
    spec.write(spec_copy)
    assert spec_copy.read_text() == spec.SPEC_PATH.read_text()
