"""The receive path shared by a live link and a replay: bytes -> decoder -> stats -> taps -> subscribers.

`Receiver.feed(data, t_ns)` decodes a chunk of bytes, counts every frame and sequence gap, hands
raw bytes and frames to the taps (the recorder) and the messages to the dispatcher, calling the
owner's hooks for HELLO and HEARTBEAT first. One thread feeds it.
"""
from __future__ import annotations

from typing import Callable

from protocol import Heartbeat, Hello, StreamDecoder
from groundstation.link.dispatch import Dispatcher
from groundstation.link.stats import LinkStats

HELLO_ID = Hello.TYPE_ID
HEARTBEAT_ID = Heartbeat.TYPE_ID


class Receiver:
    def __init__(self, on_hello: Callable | None = None, on_heartbeat: Callable | None = None,
                 on_frames: Callable | None = None) -> None:
        self.decoder = StreamDecoder()
        self.stats = LinkStats(self.decoder)
        self.dispatcher = Dispatcher()
        self.taps: tuple = ()
        self.on_hello = on_hello
        self.on_heartbeat = on_heartbeat
        self.on_frames = on_frames

    def end_partial_frame(self) -> None:
        """The port was reopened: a frame cut by the reopen is dropped (and counted), not joined
        to the bytes that come next."""
        self.decoder.feed(b"\x00")          # not counted in stats.bytes_rx: not from the port

    def feed(self, data: bytes, t_ns: int = 0) -> int:
        taps = self.taps
        for tap in taps:
            tap.on_rx_bytes(t_ns, data)
        self.stats.bytes_rx += len(data)
        packets = self.decoder.feed(data)
        if not packets:
            return 0
        stats = self.stats
        dispatch = self.dispatcher.dispatch
        for packet in packets:
            message = packet.message
            type_id = message.TYPE_ID
            if type_id == HELLO_ID:
                stats.restart_sequence()
            stats.count_rx(packet.seq)
            for tap in taps:
                tap.on_rx_frame(t_ns, packet.frame)
            if type_id == HELLO_ID and self.on_hello:
                self.on_hello(message, packet.frame)
            elif type_id == HEARTBEAT_ID and self.on_heartbeat:
                self.on_heartbeat(message)
            dispatch(message)
        if self.on_frames:
            self.on_frames(len(packets))
        return len(packets)

    def add_tap(self, tap) -> None:
        """`tap` has on_rx_bytes(t_ns, data), on_rx_frame(t_ns, frame), on_tx_frame(t_ns, frame)."""
        self.taps = self.taps + (tap,)

    def remove_tap(self, tap) -> None:
        self.taps = tuple(t for t in self.taps if t is not tap)
