"""A lean spin loop for the Sixton nodes: subscriptions and timers are served straight from one
wait set; services, clients, QoS events and guard conditions are left to a standard rclpy
executor, called only when one of them is ready (or every ``housekeeping_period_s``).

Why: rclpy's SingleThreadedExecutor rebuilds its wait set in Python on every spin_once, for
every entity of the node (a lifecycle node has a dozen services and their QoS event handlers).
Measured on this 2-core VM with py-spy during a lockstep run: 30 to 70 % of each node's CPU
time went there, and the 100 Hz loop crosses four processes per step. Here a wake-up costs a
few C calls per entity, and all waiting messages of a subscription are taken at once.

The loop uses rclpy's implementation handles (``rclpy.impl.implementation_singleton``) as
rclpy's own executors do; the versions are pinned in requirements.lock.
"""
from __future__ import annotations

import time

from rclpy.callback_groups import CallbackGroup
from rclpy.executors import SingleThreadedExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.subscription import Subscription

from .schema import Param

# the logging nodes' (recorder, Rerun bridge) batched reading, a lever of the real-time path
# (scripts/bench_realtime.py --levers): fewer wake-ups competing with the control path
WAKE_PERIOD = Param("wake_period_s", 0.0, "read in batches: wake at most once per this period and take every "
                    "message that arrived; 0: wake on every message [s]", (0.0, 1.0))


class _ServedByHotLoop(CallbackGroup):
    """Entities in this group are never run by the fallback executor (it skips what it cannot
    execute, also when building its wait set): the hot loop serves them."""

    def can_execute(self, entity) -> bool:
        return False

    def beginning_execution(self, entity) -> bool:
        return False

    def ending_execution(self, entity) -> None:
        pass


class HotLoop:
    """Spin one node. ``spin_once(timeout_s)`` serves what is ready, ``spin_until(done)`` loops.

    ``wake_period_s`` > 0 (the logging nodes' batched reading): after a wake-up the loop sleeps
    until this long after it, so that it wakes at most 1 / wake_period_s times a second and takes
    what arrived meanwhile in one go; the subscriptions' QoS depth must hold that long's messages
    (RECORD_QOS holds 100 s of the 100 Hz streams)."""

    def __init__(self, node, housekeeping_period_s: float = 0.1, wake_period_s: float = 0.0):
        if not wake_period_s >= 0:
            raise ValueError(f"wake_period_s must be >= 0 [s], got {wake_period_s!r}")
        self.wake_period_s = wake_period_s
        self._next_wake = 0.0
        self.node = node
        self.context = node.context
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(node)
        self.group = _ServedByHotLoop()
        self.housekeeping_period_s = housekeeping_period_s
        self._next_housekeeping = 0.0

    def _adopt(self, entities) -> list:
        entities = list(entities)  # rclpy hands out generators
        for entity in entities:
            if entity.callback_group is not self.group:
                entity.callback_group = self.group
        return entities

    def spin_once(self, timeout_s: float) -> None:
        if self.wake_period_s > 0:
            pause = self._next_wake - time.monotonic()
            if pause > 0:
                time.sleep(min(pause, timeout_s))
                if time.monotonic() < self._next_wake:
                    return
            self._next_wake = time.monotonic() + self.wake_period_s
        node = self.node
        subs = self._adopt(node.subscriptions)  # re-read: a lifecycle transition adds and removes them
        timers = self._adopt(node.timers)
        services, clients = list(node.services), list(node.clients)
        now = time.monotonic()
        timeout_s = max(0.0, min(timeout_s, self._next_housekeeping - now))
        wait_set = _rclpy.WaitSet(len(subs), 0, len(timers), len(clients), len(services), 0, self.context.handle)
        wait_set.clear_entities()
        for sub in subs:
            wait_set.add_subscription(sub.handle)
        for timer in timers:
            wait_set.add_timer(timer.handle)
        for client in clients:
            wait_set.add_client(client.handle)
        for service in services:
            wait_set.add_service(service.handle)
        wait_set.wait(round(timeout_s * 1e9))
        if not self.context.ok():
            return
        ready_timers = wait_set.get_ready_entities("timer")
        ready_others = len(wait_set.get_ready_entities("service")) + len(wait_set.get_ready_entities("client"))
        for sub in subs:
            self._drain(sub)
        if ready_timers:
            for timer in timers:
                if timer.handle.pointer in ready_timers:
                    timer.handle.call_timer()
                    timer.callback()
        if ready_others or time.monotonic() >= self._next_housekeeping:
            # services (parameters, lifecycle), clients, QoS events, guard conditions
            for _ in range(max(1, ready_others)):
                try:
                    self.executor.spin_once(timeout_sec=0.0)
                except _rclpy.RCLError as exc:
                    # e.g. a lifecycle transition requested twice (a client's retry): rclpy raises
                    # in the service callback; the request goes unanswered, the node flies on
                    self.node.get_logger().error(f"service request failed: {exc}")
            self._next_housekeeping = time.monotonic() + self.housekeeping_period_s

    @staticmethod
    def _drain(sub: Subscription) -> None:
        """Every message waiting in one subscription, in order."""
        with_info = sub._callback_type is not Subscription.CallbackType.MessageOnly
        while True:
            taken = sub.handle.take_message(sub.msg_type, sub.raw)
            if taken is None:
                return
            if with_info:
                sub.callback(*taken)
            else:
                sub.callback(taken[0])

    def spin_until(self, done=lambda: False, timeout_s: float = 0.1) -> None:
        while self.context.ok() and not done():
            self.spin_once(timeout_s)
