"""Starting and stopping the stack's nodes as processes, the way ``ros2 run`` does.

Each node runs as ``ros2 run <pkg> <exe> --ros-args --params-file ...`` where a ``ros2`` CLI
exists, else as the same installed executable ``<prefix>/lib/<pkg>/<exe>`` found through the
ament index (the lookup ros2run does). Output goes to one log file per node. Stopping sends
SIGINT, then SIGTERM, then SIGKILL, each after a grace period, and reports every exit status.
"""
from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path


class LaunchError(RuntimeError):
    """A node cannot be started (executable missing) or died."""


@dataclass
class NodeSpec:
    """One node of a run."""

    label: str                      # short name in logs and reports
    package: str
    executable: str
    params_files: list[Path] = field(default_factory=list)
    respawn: bool = False           # restart when it dies before the run ends (like launch's respawn)
    respawn_delay_s: float = 0.3
    max_respawns: int = 3
    niceness: int = 0               # > 0: lower CPU priority (nodes off the loop's critical path)
    fifo_priority: int = 0          # > 0: SCHED_FIFO at this priority (1..99), every thread of the node
    cpus: tuple[int, ...] = ()      # non-empty: the CPUs the node may run on (sched_setaffinity)
    netns: str | None = None        # run in this network namespace (ip netns exec): a computer apart
    node_name: str | None = None    # the node's name instead of its default (-r __node:=...)
    parameters: dict = field(default_factory=dict)  # name -> value, after the files (-p name:=value)


def executable_path(package: str, executable: str) -> Path:
    """``<prefix>/lib/<pkg>/<exe>`` via the ament index, as ros2run resolves it."""
    from ament_index_python.packages import PackageNotFoundError, get_package_prefix

    try:
        prefix = get_package_prefix(package)
    except PackageNotFoundError:
        raise LaunchError(f"package {package} is not installed (run scripts/setup.sh)") from None
    path = Path(prefix) / "lib" / package / executable
    if not (path.is_file() and os.access(path, os.X_OK)):
        raise LaunchError(f"{package} has no executable {executable} at {path}")
    return path


def command_for(spec: NodeSpec) -> list[str]:
    ros_args = ["--ros-args"]
    if spec.node_name:
        ros_args += ["-r", f"__node:={spec.node_name}"]
    for f in spec.params_files:
        ros_args += ["--params-file", str(f)]
    for name, value in spec.parameters.items():
        ros_args += ["-p", f"{name}:={value!r}"]
    prefix = ["ip", "netns", "exec", spec.netns] if spec.netns else []
    if shutil.which("ros2"):
        return [*prefix, "ros2", "run", spec.package, spec.executable, *ros_args]
    return [*prefix, str(executable_path(spec.package, spec.executable)), *ros_args]


def apply_scheduling(spec: NodeSpec) -> None:
    """In the child before exec: every thread the node starts inherits this (DDS's included)."""
    if spec.niceness:
        os.nice(spec.niceness)
    if spec.cpus:
        os.sched_setaffinity(0, spec.cpus)
    if spec.fifo_priority:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(spec.fifo_priority))


def fifo_refusal(priority: int) -> str | None:
    """Why this host refuses SCHED_FIFO at ``priority`` to a child process, or None if it allows it."""
    probe = ("import os, sys\n"
             "try:\n"
             f"    os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param({int(priority)}))\n"
             "except OSError as exc:\n"
             "    sys.exit(str(exc))\n")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=30)
    return None if done.returncode == 0 else (done.stderr.strip() or f"exit {done.returncode}")


@dataclass
class RunningNode:
    spec: NodeSpec
    process: subprocess.Popen
    log_path: Path
    started: float
    respawns: int = 0
    exit_codes: list[int] = field(default_factory=list)  # of earlier incarnations


class ProcessGroup:
    """The processes of one run (environment shared: its ROS domain)."""

    def __init__(self, log_dir: Path, env: dict[str, str]):
        self.log_dir = log_dir
        self.env = env
        self.nodes: dict[str, RunningNode] = {}
        log_dir.mkdir(parents=True, exist_ok=True)

    def start(self, spec: NodeSpec) -> RunningNode:
        command = command_for(spec)
        log_path = self.log_dir / f"{spec.label}.log"
        previous = self.nodes.get(spec.label)
        if not previous:
            log_path.write_text("")
        # appending (O_APPEND): the orchestrator's own lines go to the end of the file while the
        # node writes to it too, instead of being overwritten at the node's offset
        log = open(log_path, "a")
        log.write(f"$ {' '.join(command)}\n")
        log.flush()
        scheduled = spec.niceness or spec.fifo_priority or spec.cpus
        process = subprocess.Popen(command, env=self.env, stdout=log, stderr=subprocess.STDOUT,
                                   start_new_session=True,  # its own group: signals reach ros2 run's child too
                                   preexec_fn=(lambda: apply_scheduling(spec)) if scheduled else None)
        log.close()
        node = RunningNode(spec, process, log_path, time.monotonic())
        if previous:
            node.respawns = previous.respawns + 1
            node.exit_codes = [*previous.exit_codes, previous.process.returncode]
        self.nodes[spec.label] = node
        return node

    def exited(self) -> list[RunningNode]:
        return [n for n in self.nodes.values() if n.process.poll() is not None]

    def log_tail(self, label: str, lines: int = 30) -> str:
        try:
            return "\n".join(self.nodes[label].log_path.read_text().splitlines()[-lines:])
        except OSError:
            return "(no log)"

    def signal(self, label: str, sig: int) -> None:
        node = self.nodes[label]
        if node.process.poll() is None:
            os.killpg(node.process.pid, sig)

    def _dump_stacks(self, labels: list[str], waited_s: float) -> None:
        """Every thread's Python stack of each node still running after SIGINT, into its log
        (sixton_core.node_runner registers SIGUSR1 for that), before the next signal."""
        for label in labels:
            with open(self.nodes[label].log_path, "a") as log:
                log.write(f"[orchestrator] still running {waited_s:.0f} s after SIGINT: its threads' stacks\n")
            try:
                self.signal(label, signal.SIGUSR1)
            except ProcessLookupError:
                pass
        if labels:
            time.sleep(0.5)   # faulthandler writes from the signal handler: little to wait for

    def stop_all(self, order: list[str] | None = None, grace_s: float = 5.0) -> dict[str, int]:
        """SIGINT, then SIGTERM, then SIGKILL; returns each node's exit code (negative: signal)."""
        labels = order or list(self.nodes)
        for label in labels:  # a stopped (SIGSTOP) node handles no signal until it runs again
            try:
                self.signal(label, signal.SIGCONT)
            except ProcessLookupError:
                pass
        for sig, wait_s in ((signal.SIGINT, grace_s), (signal.SIGTERM, 3.0), (signal.SIGKILL, 3.0)):
            alive = [lb for lb in labels if self.nodes[lb].process.poll() is None]
            if not alive:
                break
            for label in alive:
                try:
                    self.signal(label, sig)
                except ProcessLookupError:
                    pass
            deadline = time.monotonic() + wait_s
            while time.monotonic() < deadline and any(self.nodes[lb].process.poll() is None for lb in alive):
                time.sleep(0.02)
            if sig == signal.SIGINT:
                self._dump_stacks([lb for lb in alive if self.nodes[lb].process.poll() is None], grace_s)
            else:
                for label in alive:
                    if self.nodes[label].process.poll() is None:
                        continue
                    with open(self.nodes[label].log_path, "a") as log:
                        log.write(f"[orchestrator] needed {signal.Signals(sig).name} to stop\n")
        return {lb: self.nodes[lb].process.wait() for lb in labels}
