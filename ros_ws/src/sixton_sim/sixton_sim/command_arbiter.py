"""Which controller's command the simulated ESCs apply (no ROS): the hot-standby arbitration.

Every controller publishes its commands, each tagged with its source (the node name); the
arbiter applies one source at a time, the *active* one, so two controllers' commands never mix
in one step (no split brain). The active source is the configured primary (or, without one, the
first source heard). It loses the role when it stops answering: in lockstep, when another
source has answered the current state and the active one has not within ``lockstep_takeover_s``
of wall time after the state was sent (sim time stands still meanwhile: the wait costs the
flight nothing, so it is long enough that a machine's hiccup does not look like a loss); in real
time, when the active source's newest command answered a state more than ``takeover_s`` of sim
time ago and another source's did not (the state it answered, not its arrival, says how fresh a
command is: a controller resumed after a hang sends answers to old states, which must not win).
In lockstep the simulator also waits, up to ``standby_wait_s`` of wall time, for every standby
that answered the previous state: a standby in step is fed exactly the primary's states, so its
commands are the primary's bit for bit (same law, same inputs), the proof that it is warm. One
that misses the wait drops out of the step (the loop does not wait for it again) and rejoins
when it answers a state before it is stepped. Until ``expected_sources`` controllers have
answered once, lockstep waits for them too (up to ``lockstep_takeover_s``): a standby whose
first answers come a few states late would start from another warm start and observer. A hung
controller (SIGSTOP) is
treated like a dead one: it stops answering. The role never goes back by itself: a controller
that resumes, or is respawned, is the standby from then on.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Command:
    """A controller's command: mv [(RPS)^2], the state it answered, when it arrived [s]."""

    source: str
    state_sequence: int
    mv: np.ndarray
    received_s: float


class CommandArbiter:
    """``receive`` every valid command; ``choose_lockstep`` / ``choose_realtime`` say which to apply."""

    def __init__(self, primary: str = "", takeover_s: float = 0.025, lockstep_takeover_s: float = 1.0,
                 standby_wait_s: float = 0.05, expected_sources: int = 1):
        for name, value in (("takeover_s", takeover_s), ("lockstep_takeover_s", lockstep_takeover_s),
                            ("standby_wait_s", standby_wait_s)):
            if not value > 0:
                raise ValueError(f"{name} must be > 0 s, got {value!r}")
        self.primary = primary
        self.takeover_s = takeover_s
        self.lockstep_takeover_s = lockstep_takeover_s
        self.standby_wait_s = standby_wait_s
        self.expected_sources = expected_sources
        self.in_step: set[str] = set()   # lockstep: the sources that answered the last state stepped
        self.active: str | None = None
        self.latest: dict[str, Command] = {}   # the newest command of each source
        self.takeovers: list[tuple[str, str]] = []  # (from, to), in order
        self._first_s: float | None = None  # when the first command of any source arrived [s]

    def receive(self, command: Command) -> None:
        if self._first_s is None:
            self._first_s = command.received_s
        held = self.latest.get(command.source)
        if held is None or command.state_sequence >= held.state_sequence:
            self.latest[command.source] = command
        if self.active is None and (not self.primary or command.source == self.primary):
            self.active = command.source

    def active_command(self) -> Command | None:
        """The active source's newest command (None before it first answers)."""
        return self.latest.get(self.active) if self.active is not None else None

    def _take_over(self, source: str) -> None:
        self.takeovers.append((self.active or "", source))
        self.active = source

    def _standby_answer(self, condition) -> Command | None:
        # the other sources in name order: a deterministic choice between several standbys
        for source in sorted(self.latest):
            if source != self.active and condition(self.latest[source]):
                return self.latest[source]
        return None

    def choose_lockstep(self, sequence: int, waited_s: float) -> Command | None:
        """The command to apply to state ``sequence``, sent ``waited_s`` [s, wall] ago; None: wait."""
        if len(self.latest) < self.expected_sources and waited_s < self.lockstep_takeover_s:
            return None   # not every controller has answered yet: the flight starts with all of them
        active = self.active_command()
        if active is not None and active.state_sequence == sequence:
            behind = [s for s in self.in_step if s != self.active and self.latest[s].state_sequence != sequence]
            if behind and waited_s < self.standby_wait_s:
                return None   # a standby in step has not answered yet
            return self._stepped(sequence, active)
        if waited_s < self.lockstep_takeover_s:
            return None  # the active source (or the primary, before it first answers) may still answer
        standby = self._standby_answer(lambda c: c.state_sequence == sequence)
        if standby is None:
            return None
        self._take_over(standby.source)
        return self._stepped(sequence, standby)

    def _stepped(self, sequence: int, chosen: Command) -> Command:
        self.in_step = {s for s, c in self.latest.items() if c.state_sequence == sequence}
        return chosen

    def choose_realtime(self, sequence: int, period_s: float) -> Command | None:
        """The command to hold for the step from state ``sequence`` (states ``period_s`` [s]
        apart); None: none fresh enough from anyone (the caller's command timeout decides then)."""
        def fresh(c: Command) -> bool:
            return (sequence - c.state_sequence) * period_s <= self.takeover_s + 1e-12

        active = self.active_command()
        if active is not None and fresh(active):
            return active
        if active is None and (self._first_s is None or sequence * period_s - self._first_s < self.takeover_s):
            return None  # the primary may not have answered yet
        standby = self._standby_answer(fresh)
        if standby is not None:
            self._take_over(standby.source)
            return standby
        return active
