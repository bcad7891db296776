"""Short fuzzing runs (CI): the firmware's FrameDecoder and whole protocol handler under libFuzzer
with ASan and UBSan, the Python decoder (C fast path and pure Python) under atheris. Each target
starts from the golden-vector seeds; a crash, a sanitizer report or an oracle failure fails the
test with libFuzzer's output. The long runs are `make -C fuzz long` (docs/RELIABILITY.md)."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import require_tools

REPO = Path(__file__).resolve().parents[2]
FUZZ_DIR = REPO / "fuzz"
BUILD = FUZZ_DIR / "build"
SMOKE_S = {"fuzz_decoder": 20, "fuzz_firmware": 40}

# one worker runs them all (they share fuzz/build: its corpora, artifacts and binaries)
pytestmark = [pytest.mark.timeout(300), pytest.mark.slow, pytest.mark.xdist_group("fuzz-build")]


@pytest.fixture(scope="module")
def fuzz_build():
    from groundstation.sim.build import build_lock

    require_tools("clang++", "make")
    with build_lock(BUILD):     # parallel workers: one make at a time in fuzz/build
        result = subprocess.run(["make", "-s", "-C", str(FUZZ_DIR), "build", "seeds"],
                                capture_output=True, text=True, timeout=300)
        (BUILD / "artifacts").mkdir(exist_ok=True)
    assert result.returncode == 0, f"make -C fuzz build failed:\n{result.stdout}\n{result.stderr}"
    return BUILD


def run_fuzzer(command: list[str], seconds: int, env=None, cwd=FUZZ_DIR) -> tuple[int, str]:
    result = subprocess.run(command, capture_output=True, text=True, timeout=seconds + 120,
                            cwd=cwd, env=env)
    return result.returncode, result.stdout + result.stderr


def executed_runs(output: str) -> int:
    match = re.search(r"Done (\d+) runs in", output)
    return int(match.group(1)) if match else 0


@pytest.mark.parametrize("target", ["fuzz_decoder", "fuzz_firmware"])
def test_libfuzzer_target_finds_nothing(fuzz_build, target):
    seconds = SMOKE_S[target]
    code, output = run_fuzzer([str(BUILD / target), f"-max_total_time={seconds}",
                               "-print_final_stats=1", "-max_len=4096",
                               f"-artifact_prefix={BUILD / 'artifacts'}/{target}-",
                               str(BUILD / "corpus" / target)], seconds)
    assert code == 0, f"{target} failed:\n{output[-6000:]}"
    runs = executed_runs(output)
    assert runs > 1000, f"{target} ran only {runs} inputs:\n{output[-3000:]}"
    print(f"{target}: {runs} inputs in {seconds} s, no crash, no sanitizer report")


@pytest.mark.parametrize("target,message", [("fuzz_decoder", "firmware and spec disagree"),
                                            ("fuzz_firmware", "the board sent a malformed frame")])
def test_libfuzzer_oracle_can_fail(fuzz_build, target, message):
    """FUZZ_SELFTEST=1 plants a fault (fuzz/firmware/*.cpp): the oracle must catch it."""
    import os
    env = dict(os.environ, FUZZ_SELFTEST="1")
    code, output = run_fuzzer([str(BUILD / target), "-runs=200",
                               f"-artifact_prefix={BUILD / 'artifacts'}/selftest-{target}-",
                               str(BUILD / "corpus" / target)], 60, env=env)
    assert code != 0 and message in output, output[-3000:]


def test_atheris_decoder_finds_nothing(tmp_path):
    pytest.importorskip("atheris", reason="pip install atheris (the `bench` extra)")
    from fuzz.seeds import write_corpus
    write_corpus(tmp_path, prefix=b"\x07")
    seconds = 25
    code, output = run_fuzzer([sys.executable, "-m", "fuzz.atheris_decoder",
                               f"-max_total_time={seconds}", "-print_final_stats=1",
                               f"-artifact_prefix={tmp_path}/", str(tmp_path)], seconds, cwd=REPO)
    assert code == 0, f"atheris decoder target failed:\n{output[-6000:]}"
    runs = executed_runs(output)
    assert runs > 1000, output[-3000:]
    print(f"atheris_decoder: {runs} inputs in {seconds} s, C and Python agree with the spec")
