"""Subscribers of received messages: callbacks or queues, by message class, name or 'all'.

Used alike by the live `Link` and by `ReplaySource`, so a subscriber cannot tell them apart.
Callbacks run on the receiving thread, in wire order: keep them short (or use a queue). An
exception in a callback is counted and kept in `callback_errors`, and never stops the link.
"""
from __future__ import annotations

import queue
import threading
from collections import deque
from typing import Callable

from protocol import CLASS_BY_NAME, MESSAGE_CLASSES
from protocol.codec import class_name

ALL = "all"


def resolve_kind(kind) -> int | None:
    """A message class, a schema name ('TELEMETRY'), a class name ('Telemetry'), a type id or
    'all' -> the type id (None = all). Raises ValueError naming the unknown kind."""
    if isinstance(kind, str):
        if kind.lower() == ALL:
            return None
        cls = CLASS_BY_NAME.get(kind.upper())
        if cls is None:
            by_class_name = {class_name(name): c for name, c in CLASS_BY_NAME.items()}
            cls = by_class_name.get(kind)
        if cls is None:
            raise ValueError(f"no message named {kind!r}; known: {', '.join(CLASS_BY_NAME)}")
        return cls.TYPE_ID
    if isinstance(kind, int):
        if kind not in MESSAGE_CLASSES:
            raise ValueError(f"no message with type id {kind:#04x}")
        return kind
    type_id = getattr(kind, "TYPE_ID", None)
    if type_id is None:
        raise ValueError(f"{kind!r} is not a message class, name or 'all'")
    return type_id


class Subscription:
    """A handle to cancel a subscription; queue subscriptions carry `.queue` and `.get()`."""

    def __init__(self, dispatcher: "Dispatcher", type_id: int | None, deliver: Callable) -> None:
        self._dispatcher = dispatcher
        self.type_id = type_id
        self.deliver = deliver
        self.queue: queue.Queue | None = None
        self.dropped = 0

    def cancel(self) -> None:
        self._dispatcher._remove(self)

    def get(self, timeout: float | None = None):
        """Next message of a queue subscription; raises queue.Empty after `timeout` seconds."""
        return self.queue.get(timeout=timeout)

    def drain(self) -> list:
        """Every message waiting in a queue subscription, oldest first."""
        items = []
        while True:
            try:
                items.append(self.queue.get_nowait())
            except queue.Empty:
                return items

    def __enter__(self) -> "Subscription":
        return self

    def __exit__(self, *exc) -> None:
        self.cancel()


class Dispatcher:
    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._by_type: dict[int | None, tuple[Subscription, ...]] = {}
        self.callback_errors: deque[tuple[str, Exception]] = deque(maxlen=16)
        self.callback_error_count = 0

    def subscribe(self, kind, callback: Callable) -> Subscription:
        """Call `callback(message)` for every received message of `kind`."""
        return self._add(Subscription(self, resolve_kind(kind), callback))

    def subscribe_queue(self, kind, maxsize: int = 10000) -> Subscription:
        """Put every received message of `kind` on `subscription.queue`. When the queue is full
        the oldest message is dropped (counted in `subscription.dropped`), so the newest wins."""
        subscription = Subscription(self, resolve_kind(kind), None)
        subscription.queue = queue.Queue(maxsize)

        def put(message, target=subscription.queue):
            try:
                target.put_nowait(message)
            except queue.Full:
                try:
                    target.get_nowait()
                except queue.Empty:
                    pass
                subscription.dropped += 1
                target.put_nowait(message)
        subscription.deliver = put
        return self._add(subscription)

    def _add(self, subscription: Subscription) -> Subscription:
        with self._lock:
            current = self._by_type.get(subscription.type_id, ())
            self._by_type[subscription.type_id] = current + (subscription,)
        return subscription

    def _remove(self, subscription: Subscription) -> None:
        with self._lock:
            current = self._by_type.get(subscription.type_id, ())
            self._by_type[subscription.type_id] = tuple(s for s in current if s is not subscription)

    def dispatch(self, message) -> None:
        by_type = self._by_type
        for subscription in by_type.get(message.TYPE_ID, ()) + by_type.get(None, ()):
            try:
                subscription.deliver(message)
            except Exception as error:  # a subscriber's bug must not stop the link
                self.callback_error_count += 1
                self.callback_errors.append((type(message).__name__, error))
