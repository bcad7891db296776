"""atheris target: the streaming decoder (C fast path and pure Python) against the spec.

    python -m fuzz.atheris_decoder [-max_total_time=600] [-runs=N] [CORPUS_DIR ...]

The first input byte picks how the rest is cut into chunks (fuzz/decoder_diff.py); the rest is
the byte stream. A crash is a disagreement (DecoderMismatch) or an exception from a decoder.
Without a corpus directory the golden-vector seeds (fuzz/seeds.py) are written to a temporary
one. Other arguments go to libFuzzer as they are (`-help=1` lists them).
"""
from __future__ import annotations

import sys
import tempfile

import atheris

with atheris.instrument_imports():
    from protocol import codec, framing  # noqa: F401  (instrumented for coverage)
    from fuzz import decoder_diff

from fuzz.seeds import write_corpus


def test_one_input(data: bytes) -> None:
    if not data:
        return
    stream = data[1:]
    decoder_diff.check_stream(stream, decoder_diff.chunks_from_seed(data[0], len(stream)))


def main(argv: list[str] | None = None) -> None:
    argv = list(sys.argv if argv is None else argv)
    if not any(not arg.startswith("-") for arg in argv[1:]):
        corpus = tempfile.mkdtemp(prefix="atheris-decoder-")
        write_corpus(corpus, prefix=b"\x07")     # the chunking byte: varied chunks
        argv.append(corpus)
    atheris.Setup(argv, test_one_input)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
