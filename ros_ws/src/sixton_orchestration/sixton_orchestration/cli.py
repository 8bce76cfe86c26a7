"""The orchestrator's command line (scripts/sixton_orchestrator.py; the console script
`sixton_orchestrator`). Run the Sixton flight stack: fly a scenario with every node as its own process, record it to
MCAP (rosbag2 layout), visualise it in Rerun and write a report.

  sixton_orchestrator.py run nominal_mpc                 the paper's nominal case with the MPC
  sixton_orchestrator.py run wind_pid --mode realtime    the wind gust with the PID, in real time
  sixton_orchestrator.py list                            the shipped scenarios
  sixton_orchestrator.py convert RUN_OR_BAG              MCAP -> .rrd (Rerun)
  sixton_orchestrator.py report RUN_DIR [RUN_DIR ...]    figures and metrics (MPC beside PID)
  sixton_orchestrator.py replay BAG [--topics ...]       publish a recorded run back
  sixton_orchestrator.py campaign robustness [--count N] [--workers 2] [--resume]
                                                         many flights in process: Parquet table, summary, plots
  sixton_orchestrator.py campaign maneuvers --holdout    the campaign's held-out seed (runs/campaign_<name>_holdout)

Run in the environment of scripts/env.sh (scripts/run.sh does that for you). Runs go to
runs/ under the directory main() is given (scripts/sixton_orchestrator.py: the repository's).
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from sixton_orchestration import scenario as scenarios
from sixton_orchestration.runner import Orchestrator, RunError


def run_dir_of(args, stamp: str | None = None) -> Path:
    """Where ``run`` writes: ``--out`` exactly as given; by default runs/<stamp>_<scenario>, with
    _<controller> added where --controller flies another law than the scenario's (``stamp``: the
    time, %Y%m%d-%H%M%S, now unless given)."""
    if args.out:
        return Path(args.out)
    shipped = scenarios.load(args.scenario)
    name = f"{stamp or time.strftime('%Y%m%d-%H%M%S')}_{shipped.name}"
    if args.controller and args.controller != shipped.controller:
        name += f"_{args.controller}"
    return args.runs_root / name


def cmd_run(args) -> int:
    scen = scenarios.load(args.scenario).with_overrides(args.controller, args.mode, args.duration)
    run_dir = run_dir_of(args)
    live, server = None, None
    if args.rerun == "live":
        import os

        from sixton_tools import rerun_view

        if os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
            live = {"mode": "spawn"}
        else:  # headless: serve the web viewer and stream into it while the run flies
            import subprocess

            rerun_view.disable_analytics()
            server = subprocess.Popen([rerun_view.rerun_binary(), "--serve-web", "--bind", args.bind,
                                       "--web-viewer-port", str(args.port), "--port", str(args.port + 1)],
                                      start_new_session=True)
            live = {"mode": "connect", "url": f"rerun+http://127.0.0.1:{args.port + 1}/proxy"}
            print(f"[orchestrator] live web viewer: http://{args.bind}:{args.port}"
                  f"/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A{args.port + 1}%2Fproxy")
    try:
        from sixton_orchestration.runner import Scheduling

        scheduling = Scheduling(off_path_niceness=args.off_path_niceness, fifo_priority=args.fifo_priority,
                                pin=args.pin_cpus, logging_wake_period_s=args.logging_wake_period)
        result = Orchestrator(scen, run_dir, respawn_controller=not args.no_respawn, domain=args.domain,
                              live_view=live, controller_netns=args.controller_netns, standby=args.standby,
                              scheduling=scheduling).run()
    except BaseException:
        if server is not None:
            server.terminate()
        raise
    print(f"[orchestrator] recorded: {result.bag_dir}")
    if args.rerun != "none":
        from sixton_tools import rerun_view

        rrd = run_dir / "run.rrd"
        rerun_view.convert(result.bag_dir, rrd)
        print(f"[orchestrator] Rerun recording: {rrd}")
        if args.rerun == "spawn":
            rerun_view.open_viewer(rrd)
        elif args.rerun == "serve":
            rerun_view.serve(rrd, bind=args.bind, port=args.port)
    if not args.no_report:
        from sixton_tools import report

        out = report.write_report([run_dir], run_dir / "report")
        print(f"[orchestrator] report: {out}")
    if server is not None:
        print("[orchestrator] the live web viewer keeps serving the run: Ctrl-C stops it")
        try:
            server.wait()
        except KeyboardInterrupt:
            server.terminate()
    return 0


def cmd_list(_args) -> int:
    for name in scenarios.available():
        print(f"{name:24s} {scenarios.load(name).description}")
    return 0


def cmd_convert(args) -> int:
    from sixton_tools import rerun_view

    bag = Path(args.bag)
    bag = bag / "bag" if (bag / "bag").is_dir() else bag
    out = Path(args.rrd) if args.rrd else (bag.parent / "run.rrd" if bag.is_dir() else bag.with_suffix(".rrd"))
    rerun_view.convert(bag, out, recover=args.recover)
    print(out)
    return 0


def cmd_report(args) -> int:
    from sixton_tools import report

    out = report.write_report([Path(p) for p in args.runs], Path(args.out) if args.out else None)
    print(out)
    return 0


def cmd_campaign(args) -> int:
    from sixton_core import jsonio

    from sixton_orchestration import campaign as campaigns

    try:
        camp = campaigns.load(args.campaign)
        camp = camp.holdout() if args.holdout else camp
        out = Path(args.out) if args.out else args.runs_root / camp.out_name()
        results = campaigns.run_campaign(args.campaign, out, workers=args.workers, resume=args.resume,
                                         count=args.count, engine=args.engine, mode=args.mode,
                                         address=args.address, run_timeout_s=args.run_timeout,
                                         record=tuple(args.record), holdout=args.holdout)
    except campaigns.CampaignError as exc:
        print(f"[campaign] error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("[campaign] interrupted: every finished run is kept; --resume continues", file=sys.stderr)
        return 130
    document = campaigns.summary_document(camp, results)
    (out / "summary.json").write_text(jsonio.dumps(document, indent=1))
    plots = campaigns.plot_summary(results, out)
    print(f"[campaign] {results} ({camp.flown} {camp.seed})")
    print(f"{'controller':>10} | {'runs':>5} {'success':>8} {'rate':>7} {'95 % Wilson':>16} | crashed")
    for controller, s in document["controllers"].items():
        lo, hi = s["wilson95"]
        print(f"{controller:>10} | {s['runs']:5d} {s['successes']:8d} {100 * s['success_rate']:6.1f}% "
              f"[{100 * lo:5.1f}, {100 * hi:5.1f}] % | {s['crashed_runs']}")
    for controller, s in document["controllers"].items():
        if "maneuvers" in s:
            print(f"[campaign] {controller}: {campaigns.maneuver_words(s['maneuvers'])}")
    print(f"[campaign] summary: {out / 'summary.json'}" + "".join(f"; plot: {p}" for p in plots))
    return 0


def cmd_replay(args) -> int:
    from sixton_tools import replay_node

    argv = ([str(args.bag), "--rate", args.rate] + (["--topics", *args.topics] if args.topics else [])
            + (["--recover"] if args.recover else []) + (["--until", str(args.until)] if args.until else []))
    return replay_node.main(argv)


def _add_run(sub) -> None:
    """The run command: fly one scenario."""
    run = sub.add_parser("run", help="fly a scenario (name or YAML path)")
    run.add_argument("scenario", nargs="?", default="nominal_mpc")
    run.add_argument("--controller", choices=["mpc", "pid"], help="override the scenario's controller")
    run.add_argument("--mode", choices=["lockstep", "realtime"], help="override the scenario's mode")
    run.add_argument("--duration", type=float, help="override the scenario's duration [s]")
    run.add_argument("--out", help="run directory, used as given (default runs/<time>_<scenario>, "
                     "+ _<controller> where --controller changes the law)")
    run.add_argument("--rerun", choices=["save", "spawn", "serve", "live", "none"], default="save",
                     help="save: .rrd beside the bag; spawn: then open it in the native viewer; "
                          "serve: then serve it in the web viewer (headless machines); live: watch the run "
                          "as it flies (native viewer, or the web viewer where there is no display)")
    run.add_argument("--bind", default="127.0.0.1", help="address the web viewer binds to (serve)")
    run.add_argument("--port", type=int, default=9090, help="web viewer port (serve)")
    run.add_argument("--domain", type=int, help="ROS domain to use (default: a free one of 1..101)")
    run.add_argument("--no-respawn", action="store_true", help="a dead controller fails the run")
    run.add_argument("--standby", action="store_true",
                     help="a hot standby controller (same law, warm): it takes over when the primary stops "
                          "answering; a dead one is respawned as the new standby")
    run.add_argument("--controller-netns", metavar="NS", help="start the controller in network namespace NS "
                     "(ip netns exec; the simulator's computer apart: use with SIXTON_NETWORK=any)")
    run.add_argument("--no-report", action="store_true")
    run.add_argument("--fifo-priority", type=int, default=0, metavar="P",
                     help="run the simulator and the controller under SCHED_FIFO at priority P (1..98; needs root or "
                          "CAP_SYS_NICE; scripts/bench_realtime.py --levers measures it)")
    run.add_argument("--pin-cpus", action="store_true",
                     help="the simulator and the controller on the last CPU, recorder, shaper and Rerun on the others")
    run.add_argument("--logging-wake-period", type=float, default=0.0, metavar="S",
                     help="the recorder and the Rerun bridge read in batches, waking at most every S seconds "
                          "(0..1; 0, the default: on every message)")
    run.add_argument("--off-path-niceness", type=int, default=10, metavar="N",
                     help="nice value of the recorder, shaper and Rerun bridge (0..19, default 10)")
    run.set_defaults(func=cmd_run)


def _add_campaign(sub) -> None:
    """The campaign command: many flights."""
    camp = sub.add_parser("campaign", help="many flights over sampled vehicles and environments")
    camp.add_argument("campaign", help="a shipped campaign (sixton_orchestration/campaigns/) or a YAML path")
    camp.add_argument("--count", type=int, help="runs per controller (default: the campaign's count)")
    camp.add_argument("--holdout", action="store_true",
                      help="fly the campaign's holdout_seed (the runs to judge on) instead of its seed (the runs to "
                           "choose on); default --out runs/campaign_<name>_holdout")
    camp.add_argument("--workers", type=int, default=2, help="processes flying in parallel")
    camp.add_argument("--resume", action="store_true", help="continue the runs already in --out")
    camp.add_argument("--out", help="results directory (default: runs/campaign_<name>)")
    camp.add_argument("--mode", choices=["inprocess", "dds"], default="inprocess",
                      help="inprocess: the nodes' objects in one process; dds: the stack as processes, lockstep")
    camp.add_argument("--engine", choices=["local", "ray"], default="local",
                      help="local: a process pool; ray: Ray tasks (a local Ray, or --address)")
    camp.add_argument("--address", help="with --engine ray: join this Ray cluster (e.g. 10.0.0.5:6379)")
    camp.add_argument("--run-timeout", type=float, default=300.0,
                      help="wall time after which a run is recorded as failed and the campaign goes on [s]")
    camp.add_argument("--record", type=int, nargs="*", default=[], metavar="RUN_INDEX",
                      help="write these runs' bags to <out>/bags/<index>_<controller> (either mode)")
    camp.set_defaults(func=cmd_campaign)


def _add_bag_commands(sub) -> None:
    """list, convert, report and replay: the scenarios and the recorded runs."""
    sub.add_parser("list", help="the shipped scenarios").set_defaults(func=cmd_list)
    conv = sub.add_parser("convert", help="recorded MCAP (run dir, bag dir or .mcap) -> .rrd")
    conv.add_argument("bag")
    conv.add_argument("--rrd")
    conv.add_argument("--recover", action="store_true", help="read a bag whose recorder was killed")
    conv.set_defaults(func=cmd_convert)
    rep = sub.add_parser("report", help="figures and metrics of one or more runs")
    rep.add_argument("runs", nargs="+")
    rep.add_argument("--out")
    rep.set_defaults(func=cmd_report)
    rp = sub.add_parser("replay", help="publish a recorded run back onto its topics")
    rp.add_argument("bag")
    rp.add_argument("--rate", choices=["realtime", "max"], default="realtime")
    rp.add_argument("--topics", nargs="*")
    rp.add_argument("--recover", action="store_true", help="read a bag whose recorder was killed")
    rp.add_argument("--until", type=float, help="stop after this much recorded time [s]")
    rp.set_defaults(func=cmd_replay)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="sixton_orchestrator.py", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    _add_run(sub)
    _add_campaign(sub)
    _add_bag_commands(sub)
    return parser


def main(argv=None, runs_root: Path | None = None) -> int:
    """The CLI; default run and campaign directories under ``runs_root`` (default ./runs)."""
    args = build_parser().parse_args(argv)
    args.runs_root = runs_root if runs_root is not None else Path("runs")
    try:
        return args.func(args)
    except scenarios.ScenarioError as exc:
        print(f"scenario error: {exc}", file=sys.stderr)
        return 2
    except RunError as exc:
        print(f"[orchestrator] run failed: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("[orchestrator] interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:   # the reader went away (| head): what it read stands
        sys.stdout = open(os.devnull, "w")
        return 0


def entry_point() -> None:
    """The console script `sixton_orchestrator`: runs/ under the working directory."""
    sys.exit(main())
