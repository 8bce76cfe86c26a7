"""HotLoop: every message once and in order, timers on time, services answered, entities made
after the loop started (a lifecycle transition) served too."""
import itertools
import statistics
import time

import pytest
import rclpy
from rcl_interfaces.srv import GetParameters
from rclpy.node import Node
from sixton_core.hot_loop import HotLoop
from std_msgs.msg import Int64


@pytest.fixture
def context(monkeypatch):
    monkeypatch.setenv("ROS_DOMAIN_ID", str(150 + int(time.time()) % 50))
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    rclpy.init()
    yield
    rclpy.try_shutdown()


def spin_for(loops, seconds: float, until=lambda: False) -> None:
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline and not until():
        for loop in loops:
            loop.spin_once(0.01)


def test_messages_arrive_once_and_in_order_and_timers_fire(context):
    talker, listener = Node("hot_talker"), Node("hot_listener")
    pub = talker.create_publisher(Int64, "/hot/numbers", 1000)
    got, ticks = [], []
    listener.create_subscription(Int64, "/hot/numbers", lambda m: got.append(m.data), 1000)
    listener.create_timer(0.02, lambda: ticks.append(time.monotonic()))
    loop = HotLoop(listener)
    spin_for([loop], 5.0, until=lambda: pub.get_subscription_count() > 0)
    for i in range(500):
        pub.publish(Int64(data=i))
    spin_for([loop], 3.0, until=lambda: len(got) >= 500)
    assert got == list(range(500))  # none lost, none twice (the fallback executor never takes them)
    ticks.clear()
    spin_for([loop], 0.5)
    assert len(ticks) >= 10 and len(ticks) <= 26  # it fires, and never more often than 50 Hz
    gaps = [b - a for a, b in itertools.pairwise(ticks)]
    assert statistics.median(gaps) >= 0.015   # a 50 Hz timer, not its ticks in a burst


def test_services_are_answered_and_late_subscriptions_are_served(context):
    server, client_node = Node("hot_server"), Node("hot_client")
    server.declare_parameter("answer", 42)
    server_loop, client_loop = HotLoop(server), HotLoop(client_node)
    client = client_node.create_client(GetParameters, "/hot_server/get_parameters")
    spin_for([server_loop, client_loop], 5.0, until=client.service_is_ready)
    future = client.call_async(GetParameters.Request(names=["answer"]))
    spin_for([server_loop, client_loop], 5.0, until=future.done)
    assert future.done() and future.result().values[0].integer_value == 42

    # a subscription made after the loop started (as a lifecycle configure does) is served too
    got = []
    server.create_subscription(Int64, "/hot/late", lambda m: got.append(m.data), 10)
    pub = client_node.create_publisher(Int64, "/hot/late", 10)
    spin_for([server_loop, client_loop], 5.0, until=lambda: pub.get_subscription_count() > 0)
    pub.publish(Int64(data=7))
    spin_for([server_loop, client_loop], 3.0, until=lambda: got)
    assert got == [7]


@pytest.mark.parametrize(("wake_period_s", "most_wake_ups"), [(0.05, 24), (0.0, None)])
def test_batched_reading_wakes_once_per_period_and_loses_nothing(context, wake_period_s, most_wake_ups):
    """wake_period_s (the logging nodes' lever): 200 messages at 200 Hz arrive all and in order,
    taken in at most 1 s / 50 ms + a few wake-ups; without it the loop wakes for nearly each."""
    talker, listener = Node("batch_talker"), Node("batch_listener")
    pub = talker.create_publisher(Int64, "/batch/numbers", 1000)
    got, stamps = [], []

    def on_number(m):
        got.append(m.data)
        stamps.append(time.monotonic())

    listener.create_subscription(Int64, "/batch/numbers", on_number, 1000)
    loop = HotLoop(listener, wake_period_s=wake_period_s)
    spin_for([loop], 5.0, until=lambda: pub.get_subscription_count() > 0)
    start = time.monotonic()
    for i in range(200):
        pub.publish(Int64(data=i))
        while time.monotonic() < start + (i + 1) * 0.005:
            loop.spin_once(0.002)
    spin_for([loop], 2.0, until=lambda: len(got) >= 200)
    assert got == list(range(200))
    wake_ups = 1 + sum(1 for a, b in itertools.pairwise(stamps) if b - a > 0.002)
    if most_wake_ups is not None:
        assert wake_ups <= most_wake_ups, wake_ups
    else:
        assert wake_ups > 100, wake_ups


def test_a_negative_wake_period_is_refused(context):
    with pytest.raises(ValueError, match="wake_period_s"):
        HotLoop(Node("batch_refused"), wake_period_s=-0.1)
