"""The vehicle's computers apart: the simulator (with the shaper, the recorder and the
orchestrator) in one network namespace, the controller in another, joined by a veth pair made by
the test, with packet loss on that link. Real time, the nominal scenario, the MPC.

Loss: ``tc netem`` where the kernel has it (it adds 2 ms of delay each way too); this VM's
kernel has no netem ("Specified qdisc kind is unknown"), so there the loss comes from nftables
(a random drop of that share of the UDP packets arriving over the link, in both namespaces: no
delay). DDS runs with scripts/fastdds_network.xml (UDP only: shared memory would bypass the
link; fast repair of lost samples: the file says why) and discovers the other side through
ROS_STATIC_PEERS. The run leaves the host's loopback
on purpose (SIXTON_NETWORK=any), which is what the option is for.

Asserted: the stack holds the nominal scenario (the scenario tests' tolerances) without loss and
at 5 % loss, and the traffic did cross the link. Reported (runs/test_netns/loss.json and the
test output): tracking, deadline misses and failsafe steps against the loss rate, 10 % included.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys

import numpy as np
import pytest
from bag_check import final_errors, read_topics, tracks
from sixton_core import jsonio
from testenv import REPO, child_env, require

RESULTS = REPO / "runs" / "test_netns"
SIM_IP, CTL_IP = "10.77.0.1", "10.77.0.2"
LOSSES_PERCENT = (0, 5, 10)
MUST_HOLD_PERCENT = 5


def _ip(*args: str, check: bool = True) -> subprocess.CompletedProcess:
    return subprocess.run(["ip", *args], capture_output=True, text=True, check=check, timeout=30)


def _in(ns: str, *cmd: str, check: bool = True) -> subprocess.CompletedProcess:
    return subprocess.run(["ip", "netns", "exec", ns, *cmd], capture_output=True, text=True, check=check,
                          timeout=30)


class Link:
    """Two namespaces and the veth pair between them (names carry the pid: parallel runs)."""

    def __init__(self):
        tag = str(os.getpid() % 100000)
        self.sim_ns, self.ctl_ns = f"sxsim{tag}", f"sxctl{tag}"
        self.sim_dev, self.ctl_dev = f"sxa{tag}", f"sxb{tag}"
        self.netem = False

    def up(self) -> None:
        _ip("netns", "add", self.sim_ns)
        _ip("netns", "add", self.ctl_ns)
        _ip("link", "add", self.sim_dev, "type", "veth", "peer", "name", self.ctl_dev)
        for ns, dev, addr in ((self.sim_ns, self.sim_dev, SIM_IP), (self.ctl_ns, self.ctl_dev, CTL_IP)):
            _ip("link", "set", dev, "netns", ns)
            _ip("-n", ns, "addr", "add", f"{addr}/24", "dev", dev)
            _ip("-n", ns, "link", "set", "lo", "up")
            _ip("-n", ns, "link", "set", dev, "up")
            _ip("-n", ns, "route", "add", "224.0.0.0/4", "dev", dev)  # DDS discovery multicast

    def down(self) -> None:
        for ns in (self.sim_ns, self.ctl_ns):
            _ip("netns", "del", ns, check=False)  # takes its end of the veth with it

    def set_loss(self, percent: int) -> str:
        """Loss on the link, both directions; returns how it is made."""
        how = []
        for ns, dev in ((self.sim_ns, self.sim_dev), (self.ctl_ns, self.ctl_dev)):
            _in(ns, "tc", "qdisc", "del", "dev", dev, "root", check=False)
            _in(ns, "nft", "delete", "table", "inet", "sixton_loss", check=False)
            if not percent:
                continue
            netem = _in(ns, "tc", "qdisc", "add", "dev", dev, "root", "netem", "delay", "2ms", "loss", f"{percent}%",
                        check=False)
            if netem.returncode == 0:
                how.append(f"netem on {dev}: 2 ms delay, {percent} % loss outgoing")
                continue
            require(shutil.which("nft") is not None,
                    f"neither tc netem ({netem.stderr.strip()}) nor nft is available to make loss "
                    "(scripts/setup_test_tools.sh installs nftables)")
            _in(ns, "nft", "add", "table", "inet", "sixton_loss")
            _in(ns, "nft", "add", "chain", "inet", "sixton_loss", "input",
                "{ type filter hook input priority 0; policy accept; }")
            _in(ns, "nft", "add", "rule", "inet", "sixton_loss", "input", "iifname", dev, "meta", "l4proto", "udp",
                "numgen", "random", "mod", "1000", "<", str(percent * 10), "drop")
            how.append(f"nft on {dev}: {percent} % of incoming UDP dropped")
        return "; ".join(how) or "none"

    def rx_bytes(self) -> dict[str, int]:
        return {dev: int(_in(ns, "cat", f"/sys/class/net/{dev}/statistics/rx_bytes").stdout)
                for ns, dev in ((self.sim_ns, self.sim_dev), (self.ctl_ns, self.ctl_dev))}


@pytest.fixture(scope="module")
def link():
    require(os.geteuid() == 0 and shutil.which("ip") is not None,
            "network namespaces need root and iproute2 (scripts/setup_test_tools.sh installs it)")
    made = Link()
    try:
        made.up()
    except subprocess.CalledProcessError as exc:
        made.down()
        require(False, f"cannot create network namespaces here: {exc.stderr.strip()}")
    yield made
    made.down()


def fly_apart(link: Link, out_dir, percent: int) -> dict:
    how = link.set_loss(percent)
    # what scripts/env.sh sets with SIXTON_NETWORK=any: the network profile instead of loopback only
    profile = str(REPO / "scripts" / "fastdds_network.xml")
    env = child_env(SIXTON_NETWORK="any", ROS_AUTOMATIC_DISCOVERY_RANGE="SUBNET", ROS_STATIC_PEERS=f"{SIM_IP};{CTL_IP}",
                    FASTRTPS_DEFAULT_PROFILES_FILE=profile, FASTDDS_DEFAULT_PROFILES_FILE=profile)
    before = link.rx_bytes()
    run = subprocess.run(["ip", "netns", "exec", link.sim_ns, sys.executable,
                          str(REPO / "scripts" / "sixton_orchestrator.py"), "run", "nominal_mpc", "--mode", "realtime",
                          "--controller-netns", link.ctl_ns, "--rerun", "none", "--no-report", "--out", str(out_dir)],
                         env=env, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    after = link.rx_bytes()
    errors, st, _ = final_errors(out_dir, "nominal_mpc")
    msgs = read_topics(out_dir / "bag", {"/sixton/controller_status", "/sixton/sim_status"})
    # failsafe answers to states of the flight (the watchdog's before the first and after the
    # last state are stamped 0 and 30 s: waiting, not flying)
    failsafe_steps = sum(m.failsafe_active for m in msgs["/sixton/controller_status"]
                         if 0.0 < m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec < st["t"][-1])
    misses = max((m.deadline_misses for m in msgs["/sixton/sim_status"]), default=0)
    return {"loss_percent": percent, "loss_made_by": how, "errors": errors, "tracks": tracks(errors),
            "deadline_misses": int(misses), "failsafe_steps": int(failsafe_steps), "steps": len(st["t"]),
            "last_state_s": float(st["t"][-1]), "lowest_altitude_after_5s_m": float(np.min(
                st["altitude"][st["t"] > 5.0])),
            "link_rx_bytes": {k: after[k] - before[k] for k in after}}


def test_stack_holds_the_nominal_scenario_across_a_lossy_link(link, tmp_path):
    results = [fly_apart(link, tmp_path / f"loss{p}", p) for p in LOSSES_PERCENT]
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / "loss.json").write_text(jsonio.dumps(results, indent=2))
    print("\nloss % | tracks | max |roll| |pitch| |yaw| err [rad] | |h| err [m] | misses | failsafe steps")
    for r in results:
        e = r["errors"]
        print(f"{r['loss_percent']:6d} | {r['tracks']!s:6} | {e['roll']:.4f} {e['pitch']:.4f} {e['yaw']:.4f} "
              f"| {e['altitude']:.4f} | {r['deadline_misses']:6d} | {r['failsafe_steps']}  ({r['loss_made_by']})")
    for r in results:
        # the run really went over the link: DDS traffic of a 30 s flight, both ways
        assert min(r["link_rx_bytes"].values()) > 100_000, r
    for r in results:
        if r["loss_percent"] <= MUST_HOLD_PERCENT:
            assert r["tracks"], r
