"""Fixtures shared by the link, client and record tests: a fake board on a pty, a connected link."""
from __future__ import annotations

import time

import pytest

from fakeboard import FakeBoard
from groundstation.link import Link
from groundstation.link.client import BoardClient


def wait_until(condition, timeout_s: float = 5.0, period_s: float = 0.01) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(period_s)
    return condition()


@pytest.fixture
def board():
    fake = FakeBoard().start()
    try:
        yield fake
    finally:
        fake.stop()


@pytest.fixture
def link(board):
    connection = Link(board.path, hello_timeout_s=3.0)
    try:
        connection.open()
        yield connection
    finally:
        connection.close()


@pytest.fixture
def client(link):
    board_client = BoardClient(link)
    try:
        yield board_client
    finally:
        board_client.close()
