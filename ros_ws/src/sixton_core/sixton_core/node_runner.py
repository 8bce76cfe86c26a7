"""The one ``main()`` of every Sixton node: init, build the node, spin, and a clean end.

A configuration error (a bad parameter, constant or profile) ends the process with exit code 2
and one line naming it, never a traceback; SIGINT/SIGTERM end it with 0. SIGUSR1 prints every
thread's Python stack to stderr and the node runs on: the orchestrator sends it to a node that
did not stop on SIGINT in time, before SIGTERM, so that its log says where it hung.
"""
from __future__ import annotations

import faulthandler
import signal
import sys
from collections.abc import Callable

import rclpy
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException

from .hot_loop import WAKE_PERIOD, HotLoop


def _spin_until_shutdown(node, loop: HotLoop) -> None:
    loop.spin_until()


def run_node(make_node: Callable, label: str, config_errors: tuple = (), spin: Callable | None = None,
             on_exit: Callable | None = None, init_kwargs: dict | None = None) -> int:
    """Run ``make_node()`` until shut down; ``spin(node, loop)`` replaces spinning until shutdown
    (``loop``: the node's HotLoop) and may return an exit code; ``on_exit(node)`` runs before the
    node is destroyed."""
    faulthandler.register(signal.SIGUSR1, all_threads=True)
    rclpy.init(**(init_kwargs or {}))
    node, code = None, 0
    try:
        node = make_node()
        # a node that declares WAKE_PERIOD (the logging nodes) reads in batches
        wake = node.get_parameter(WAKE_PERIOD.name).value if node.has_parameter(WAKE_PERIOD.name) else 0.0
        loop = HotLoop(node, wake_period_s=wake)
        code = (spin or _spin_until_shutdown)(node, loop) or 0
    except (*config_errors, ParameterException) as exc:
        print(f"{label}: configuration error: {exc}", file=sys.stderr)
        code = 2
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        # SIGINT/SIGTERM invalidate the context while a callback may still be publishing:
        # that is a clean stop, anything else is a real error
        if rclpy.ok():
            raise
    finally:
        if node is not None:
            if on_exit is not None:
                on_exit(node)
            node.destroy_node()
        rclpy.try_shutdown()
    return code
