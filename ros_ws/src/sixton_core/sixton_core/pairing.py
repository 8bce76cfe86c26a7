"""Which reference answers which state (no ROS): the controllers' pairing of /sixton/state with
/sixton/reference, and lockstep's re-sent states.

In lockstep (``sync``) each state is answered with the reference stamped for it, in order: the
two topics may arrive in either order, so a state waits (at most ``max_waiting``) for its
reference, and references are kept by stamp (the newest ``max_references``). A replay of a bag
whose recorder lagged on one topic delivers one stream up to a reader's queue depth ahead of the
other, so the node sizes both bounds from its queue depth. No state is lost: one that overflows
the waiting bound is released with the latest reference and counted (``released_on_overflow``),
as the watchdog releases states whose reference never comes (``released_on_timeout``).
Otherwise a state is answered at once with the latest reference. A state whose sequence was
answered already is a re-send (the simulator repeats a state nobody answered in time): the same
answer goes out again and the law does not step twice.

Stamps are integer nanoseconds, states and references opaque objects (messages in the nodes,
anything in tests).
"""
from __future__ import annotations

from collections import OrderedDict


class StateReferencePairing:
    """Feed it states and references; it says which (state, reference) pairs to answer now."""

    MIN_REFERENCES, MIN_WAITING = 64, 16

    def __init__(self, sync: bool, max_references: int = MIN_REFERENCES, max_waiting: int = MIN_WAITING):
        self.sync = sync
        self.max_references, self.max_waiting = max_references, max_waiting
        self.latest = None                     # the newest reference, whatever its stamp
        self._references: OrderedDict[int, object] = OrderedDict()
        self._waiting: list[tuple[int, object]] = []
        self.answered_sequence: int | None = None
        # states answered with the latest, not their own, reference: beyond max_waiting, and
        # taken by the watchdog (take_waiting)
        self.released_on_overflow = 0
        self.released_on_timeout = 0

    @classmethod
    def for_queue_depth(cls, sync: bool, queue_depth: int) -> StateReferencePairing:
        """Bounds that hold what a reader queue of ``queue_depth`` can deliver ahead (at least the
        defaults): a replayed stream may run that far ahead of the other."""
        return cls(sync, max_references=max(cls.MIN_REFERENCES, queue_depth),
                   max_waiting=max(cls.MIN_WAITING, queue_depth))

    def add_reference(self, stamp_ns: int, reference) -> list[tuple[object, object]]:
        """A reference arrived; returns the waiting states it (and those before it) now answer."""
        self.latest = reference
        self._references[stamp_ns] = reference
        while len(self._references) > self.max_references:
            self._references.popitem(last=False)
        return self._drain()

    def add_state(self, stamp_ns: int, state) -> list[tuple[object, object | None]]:
        """A state arrived; returns the pairs to answer now (reference None: none received yet)."""
        if not self.sync:
            return [(state, self.latest)]
        self._waiting.append((stamp_ns, state))
        overflow = len(self._waiting) - self.max_waiting
        released = self._release(overflow) if overflow > 0 else []
        self.released_on_overflow += len(released)
        return released + self._drain()

    def take_waiting(self) -> list[tuple[object, object | None]]:
        """The waiting states with the latest reference (their own did not come in time)."""
        released = self._release(len(self._waiting))
        self.released_on_timeout += len(released)
        return released

    @property
    def released_unpaired(self) -> int:
        """Every state answered with the latest, not its own, reference."""
        return self.released_on_overflow + self.released_on_timeout

    @property
    def waiting(self) -> int:
        return len(self._waiting)

    def is_resend(self, sequence: int) -> bool:
        """True if ``sequence`` was answered last (a lockstep re-send)."""
        return self.answered_sequence is not None and sequence == self.answered_sequence

    def mark_answered(self, sequence: int) -> None:
        self.answered_sequence = sequence

    def _release(self, count: int) -> list[tuple[object, object | None]]:
        released, self._waiting = self._waiting[:count], self._waiting[count:]
        return [(state, self.latest) for _, state in released]

    def _drain(self) -> list[tuple[object, object]]:
        out = []
        while self._waiting:
            stamp, state = self._waiting[0]
            reference = self._references.get(stamp)
            if reference is None:
                break
            self._waiting.pop(0)
            out.append((state, reference))
        return out
