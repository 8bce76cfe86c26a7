#!/usr/bin/env python3
"""Stability margins of both controllers' unconstrained linear laws (the paper's future work),
and the delay margin checked in the nonlinear simulation.

Analytic (python-control): the plant is eq. 3 discretised (the MPC's prediction model, inputs in
normalised MVs), the MPC its unconstrained first move closed through its disturbance observer
(sixton_mpc/linear_law.py), the PID its cascade linearised at hover (sixton_baseline/pid.py
pid_linear_law); one sample of computation delay between controller and plant; the loop is broken
at the plant input (six rotor channels). Reported: the multivariable disk margin (balanced,
skew 0) and, loop at a time per rotor channel with the others closed, the classical gain and
phase margins, their crossovers and the delay margin (phase margin / crossover).

Nonlinear check: the nominal scenario flown in process with a command delay of 0, 1, 2, ...
periods (SixtonSimulator command_delay_steps) until the flight fails (the envelope sweep's
success criteria, scripts/bench_envelope.py), both controllers.

  scripts/bench_margins.py [--out bench_out] [--max-delay 40]

Writes bench_out/margins.json, bench_out/margins_bode.png, bench_out/margins_nyquist.png.
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from sixton_orchestration import inprocess
from sixton_orchestration import scenario as scenarios

from sixton_bench import harness


def laws(vehicle) -> dict:
    """name -> (controller state space K (u = K y), plant (A, B), sample time) for each law."""
    from sixton_baseline.pid import build_pid, pid_linear_law
    from sixton_mpc.linear_law import mpc_linear_law
    from sixton_mpc.parameters import build_controller

    out = {}
    for name, profile in (("mpc_flight", "flight"), ("mpc_paper", "paper")):
        ctl = build_controller(vehicle, {"profile": profile})
        law = mpc_linear_law(ctl)
        out[name] = ((law.A, law.B, law.C, law.D), (ctl.model.A, ctl.model.B), law.sample_time_s)
    pid = build_pid(vehicle, {})
    plant = out["mpc_paper"][1]
    out["pid"] = (pid_linear_law(pid), plant, pid.dt)
    return out


def plant_with_motor_lag(vehicle, ts: float) -> tuple[np.ndarray, np.ndarray]:
    """(A, B) of eq. 3 behind the rotors' first-order lag (the simulator's motor time constant),
    ZOH-discretised together; states [x (8); the rotors' normalised MVs (6)]. The lag acts on the
    rotor speed, and at hover on the MV (speed^2) with the same time constant."""
    from scipy.linalg import expm
    from sixton_core.vehicle import linear_model
    from sixton_mpc.formulation import prediction_model

    A_c, B_c = linear_model(vehicle)
    model = prediction_model(vehicle, ts)
    B_n = B_c * vehicle.battery_gain(vehicle.nominal_voltage_v) * model.mv_half_range
    tau = vehicle.motor_time_constant_s
    M = np.zeros((8 + 6 + 6, 8 + 6 + 6))
    M[:8, :8], M[:8, 8:14] = A_c, B_n
    M[8:14, 8:14], M[8:14, 14:] = -np.eye(6) / tau, np.eye(6) / tau
    Md = expm(M * ts)
    return Md[:14, :14], Md[:14, 14:]


def loops(K, plant, ts):
    """M = K P z^-1 (positive feedback, 6 x 6) as a python-control state space; P's output is its
    first 8 states (the measured state)."""
    import control

    n = plant[0].shape[0]
    P = control.ss(plant[0], plant[1], np.eye(n)[:8], np.zeros((8, 6)), ts)
    Kc = control.ss(*K, ts)
    delay = control.ss(np.zeros((6, 6)), np.eye(6), np.eye(6), np.zeros((6, 6)), ts)
    return control.minreal(Kc * P * delay, verbose=False)


def crossover_margins(Lj, ts) -> dict:
    """Classical margins of a SISO discrete loop from its frequency response on a fine grid: the
    gain margin at the first phase crossing of -180 deg, the phase margin (wrapped to
    (-180, 180]) at the highest gain crossover, and the delay margin there (phase / frequency).
    inf (no phase crossing) and nan (no gain crossover) are null in margins.json."""
    omega = np.logspace(-3, math.log10(math.pi / ts * 0.999), 20000)
    resp = np.array([complex(Lj(np.exp(1j * w * ts))) for w in omega])
    mag = np.abs(resp)
    cross = np.where(np.diff(np.sign(mag - 1.0)) != 0)[0]
    pm = wc = math.nan
    if len(cross):
        k = cross[-1]
        wc = float(omega[k])
        pm = float(np.degrees(np.angle(-resp[k])))   # 180 deg + phase, wrapped
    wrapped = np.angle(resp)
    flips = np.where((np.diff(np.sign(wrapped)) != 0) & (np.abs(np.diff(wrapped)) > math.pi))[0]
    gm = float(1.0 / mag[flips[0]]) if len(flips) else math.inf
    delay = math.radians(pm) / wc if math.isfinite(pm) and pm > 0 else math.nan
    return {"gain_margin": gm, "phase_margin_deg": pm, "gain_crossover_radps": wc, "delay_margin_s": delay,
            "delay_margin_steps": delay / ts if math.isfinite(delay) else math.nan}


def delay_margin_steps(M, ts, limit: int = 200) -> int:
    """Largest number of extra whole periods of delay on all six channels that the closed loop
    stays stable with (the discrete-time delay margin of the multivariable loop)."""
    import control

    delay = control.ss(np.zeros((6, 6)), np.eye(6), np.eye(6), np.zeros((6, 6)), ts)
    loop = M
    for extra in range(limit + 1):
        closed = control.feedback(loop, np.eye(6), sign=1)
        if not np.all(np.abs(control.poles(closed)) < 1.0):
            return extra - 1
        loop = loop * delay
    return limit


def first_unstable_mode_hz(M, ts, extra: int) -> float:
    """Frequency [Hz] of the closed loop's largest pole with ``extra`` periods of delay added
    (the mode that goes unstable first when the delay margin is exceeded by one period)."""
    import control

    delay = control.ss(np.zeros((6, 6)), np.eye(6), np.eye(6), np.zeros((6, 6)), ts)
    loop = M
    for _ in range(extra):
        loop = loop * delay
    poles = control.poles(control.feedback(loop, np.eye(6), sign=1))
    worst = poles[np.argmax(np.abs(poles))]
    return float(abs(np.angle(worst)) / ts / (2 * math.pi))


def margins(M, ts) -> dict:
    import control

    L = -M   # negative-feedback loop transfer at the plant input
    omega = np.logspace(-2, math.log10(math.pi / ts * 0.999), 600)
    dm, dgm, dpm = control.disk_margins(L, omega, skew=0.0)
    per_channel = []
    for j in range(6):
        select = np.eye(6)
        select[j, j] = 0.0
        T = control.feedback(M, control.ss([], [], [], select, ts), sign=1)   # the other loops closed
        per_channel.append({"rotor": j + 1, **crossover_margins(-T[j, j], ts)})
    closed = control.feedback(L, np.eye(6))
    return {"closed_loop_stable": bool(np.all(np.abs(control.poles(closed)) < 1.0)), "disk_margin": float(dm),
            "disk_gain_margin": float(dgm), "disk_phase_margin_deg": float(dpm), "loop_at_a_time": per_channel,
            "delay_margin_extra_steps": delay_margin_steps(M, ts)}


def tail_oscillation(data, tail_s: float = 3.0) -> dict:
    """The last ``tail_s`` of a flight: peak-to-peak of altitude [m] and roll [rad], and the
    altitude's dominant frequency [Hz] (a delay that the linear analysis calls unstable can leave
    a bounded oscillation the verdict's settling bands accept)."""
    st = data.state
    tail = st.t >= st.t[-1] - tail_s
    h = np.asarray(st["altitude"][tail], dtype=float)
    spectrum = np.abs(np.fft.rfft(h - h.mean()))
    freqs = np.fft.rfftfreq(len(h), d=float(np.median(np.diff(st.t[tail]))))
    return {"altitude_tail_ptp_m": float(np.ptp(h)), "roll_tail_ptp_rad": float(np.ptp(st["roll"][tail])),
            "altitude_tail_hz": float(freqs[1 + np.argmax(spectrum[1:])]) if len(h) > 2 else math.nan}


def delay_check(max_delay: int) -> dict:
    """Smallest command delay [periods] at which the nominal flight fails, per controller."""
    from bench_envelope import success

    out = {}
    for controller in ("mpc", "pid"):
        base = scenarios.load("nominal_mpc").with_overrides(controller=controller)
        flights = []
        for delay in range(max_delay + 1):
            sc = scenarios.parse({"controller": controller, "duration_s": 20.0, "setpoints": base.setpoints,
                                  "disturbances": {"command_delay_steps": delay}}, f"delay_{delay}")
            try:
                data = inprocess.fly(sc)
                verdict = success(data)
                ok, why = verdict["success"], {k: verdict[k] for k in ("no_ground_contact", "tilt_limit_held",
                                                                        "settled")}
                why.update(tail_oscillation(data))
            except Exception as exc:
                ok, why = False, {"error": f"{type(exc).__name__}: {exc}"}
            flights.append({"delay_steps": delay, "success": ok, **why})
            tail = (f" (last 3 s: altitude {why['altitude_tail_ptp_m'] * 1e3:.1f} mm peak to peak at "
                    f"{why['altitude_tail_hz']:.1f} Hz, roll {why['roll_tail_ptp_rad']:.4f} rad)"
                    if "altitude_tail_ptp_m" in why else "")
            print(f"  {controller}: delay {delay} steps: {'flies' if ok else 'fails'}{tail}", flush=True)
            if not ok:
                break
        failing = next((f["delay_steps"] for f in flights if not f["success"]), None)
        out[controller] = {"first_failing_delay_steps": failing, "flights": flights}
    return out


def plots(systems: dict, out: Path) -> list[str]:
    import control
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    nyq, ax_n = plt.subplots(figsize=(6, 6))
    for name, (M, ts) in systems.items():
        L = -M
        omega = np.logspace(-1, math.log10(math.pi / ts * 0.999), 500)
        sv = np.array([np.linalg.svd(L(np.exp(1j * w * ts)), compute_uv=False) for w in omega])
        axes[0].loglog(omega, sv[:, 0], label=f"{name} max singular value")
        axes[0].loglog(omega, sv[:, 3], "--", label=f"{name} 4th singular value")
        select = np.eye(6)
        select[0, 0] = 0.0
        L1 = -control.feedback(M, control.ss([], [], [], select, ts), sign=1)[0, 0]
        resp = np.array([complex(L1(np.exp(1j * w * ts))) for w in omega])
        axes[1].semilogx(omega, np.degrees(np.unwrap(np.angle(resp))), label=f"{name}, rotor 1 loop")
        ax_n.plot(resp.real, resp.imag, label=name)
        ax_n.plot(resp.real, -resp.imag, ":", lw=0.6)
    axes[0].axhline(1.0, color="k", lw=0.5)
    axes[0].set_ylabel("|L(e^jwT)| (singular values)")
    axes[0].legend(fontsize=7)
    axes[1].set_ylabel("phase of L_1 [deg]")
    axes[1].set_xlabel("frequency [rad/s]")
    axes[1].legend(fontsize=7)
    fig.suptitle("Loop at the plant input, one sample of delay: singular values; rotor 1 loop at a time")
    fig.tight_layout()
    fig.savefig(out / "margins_bode.png", dpi=90)
    ax_n.plot([-1], [0], "r+", ms=12)
    ax_n.set_xlim(-3, 1.5)
    ax_n.set_ylim(-2.5, 2.5)
    ax_n.set_aspect("equal")
    ax_n.grid(alpha=0.3)
    ax_n.legend(fontsize=7)
    ax_n.set_title("Nyquist, rotor 1 loop at a time (others closed)")
    nyq.tight_layout()
    nyq.savefig(out / "margins_nyquist.png", dpi=90)
    plt.close(fig)
    plt.close(nyq)
    return [str(out / "margins_bode.png"), str(out / "margins_nyquist.png")]


def main() -> int:
    parser = harness.parser(__doc__)
    parser.add_argument("--max-delay", type=int, default=40, help="largest command delay to fly [periods]")
    args = parser.parse_args()
    from sixton_core.vehicle import VehicleParams, default_params_path

    vehicle = VehicleParams.from_yaml(default_params_path())
    results, systems = {}, {}
    print(f"{'law':12s} {'stable':>6s} {'disk margin':>11s} {'disk GM':>8s} {'disk PM':>8s} | "
          f"{'min loop GM':>11s} {'min loop PM':>11s} {'delay margin':>18s}")
    for name, (K, plant, ts) in laws(vehicle).items():
        M = loops(K, plant, ts)
        systems[name] = (M, ts)
        m = margins(M, ts)
        # the same law on the plant with the rotors' 20 ms lag, which the laws' models leave out
        # (the MPC's lag_compensation_steps accounts for it as dead time)
        with_lag = loops(K, plant_with_motor_lag(vehicle, ts), ts)
        m["delay_margin_extra_steps_with_motor_lag"] = delay_margin_steps(with_lag, ts)
        m["first_unstable_mode_hz"] = first_unstable_mode_hz(M, ts, m["delay_margin_extra_steps"] + 1)
        m["first_unstable_mode_hz_with_motor_lag"] = first_unstable_mode_hz(
            with_lag, ts, m["delay_margin_extra_steps_with_motor_lag"] + 1)
        results[name] = m
        lat = m["loop_at_a_time"]
        print(f"{name:12s} {m['closed_loop_stable']!s:>6s} {m['disk_margin']:11.3f} {m['disk_gain_margin']:8.2f} "
              f"{m['disk_phase_margin_deg']:7.1f}° | {min(c['gain_margin'] for c in lat):11.2f} "
              f"{min(c['phase_margin_deg'] for c in lat):10.1f}° {m['delay_margin_extra_steps']:6d} extra steps "
              f"({m['delay_margin_extra_steps_with_motor_lag']} with the motors' lag)")
    print("\nDelay check in the nonlinear simulation (nominal scenario, command delay in periods):")
    check = delay_check(args.max_delay)
    for controller, c in check.items():
        analytic = results["mpc_flight" if controller == "mpc" else "pid"]["delay_margin_extra_steps"]
        print(f"  {controller}: fails first at {c['first_failing_delay_steps']} steps; linear analysis: stable with "
              f"1 + {analytic} steps of delay, unstable with {analytic + 2}")
    out = Path(args.out)
    out.mkdir(exist_ok=True)
    payload = {"analytic": results, "nonlinear_delay_check": check, "plots": plots(systems, out)}
    harness.write_json(out / "margins.json", payload)
    print(f"wrote {out / 'margins.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
