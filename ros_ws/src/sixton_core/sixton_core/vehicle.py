"""Sixton vehicle constants and nonlinear 6-DOF dynamics (no ROS).

In sixton_core because the simulator flies this model and both controllers linearise it
(``linear_model``): neither controller depends on the simulator. The simulator's C substeps
(sixton_sim/csrc/sixton_dynamics.c) mirror ``derivative``, which stays their reference.

Frames (REP-103): world ENU, body FLU. Rotor order and signs are those of the paper's eq. 3:
rotors 1, 3, 5 upper, 2, 4, 6 lower; pairs (1,2) on arm A at (-l_f, -l_s), (3,4) on arm B at
(+l_b, 0), (5,6) on arm C at (-l_f, +l_s); the upper rotors' drag torque acts along +z body.

State vector (19): position [m, world], velocity [m/s, world], quaternion body->world
[w, x, y, z], body rates [rad/s, body FLU], rotor speeds [RPS, rotors 1..6].
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import yaml

UPPER = np.array([True, False, True, False, True, False])  # rotors 1..6
N_STATE = 19
POS, VEL, QUAT, RATES, ROTORS = slice(0, 3), slice(3, 6), slice(6, 10), slice(10, 13), slice(13, 19)


class VehicleConfigError(ValueError):
    """A vehicle constant is missing, of the wrong type, or physically impossible."""


def _number(data: dict, path: str) -> float:
    node = data
    for key in path.split("."):
        if not isinstance(node, dict) or key not in node:
            raise VehicleConfigError(f"vehicle constant '{path}' is missing")
        node = node[key]
    if isinstance(node, bool) or not isinstance(node, (int, float)) or not math.isfinite(node):
        raise VehicleConfigError(f"vehicle constant '{path}' must be a finite number, got {node!r}")
    return float(node)


def _pair(data: dict, path: str) -> tuple[float, float]:
    node = data
    for key in path.split("."):
        if not isinstance(node, dict) or key not in node:
            raise VehicleConfigError(f"vehicle constant '{path}' is missing")
        node = node[key]
    if not (isinstance(node, list) and len(node) == 2):
        raise VehicleConfigError(f"vehicle constant '{path}' must be [min, max], got {node!r}")
    low, high = (_number({"v": v}, "v") for v in node)
    if not 0 < low < high:
        raise VehicleConfigError(f"vehicle constant '{path}': need 0 < min < max, got {node!r}")
    return low, high


@dataclass(frozen=True)
class VehicleParams:
    """Constants of the Sixton, as loaded (see config/sixton_vehicle.yaml) and derived.

    Units: SI, rotor speeds in RPS (revolutions per second) unless a name says RPM, and
    thrust/torque coefficients per (RPS)^2 of actual rotor speed.
    """

    mass_kg: float
    gravity_mps2: float
    inertia_kgm2: np.ndarray          # diag (Jx, Jy, Jz)
    l_s_m: float                      # lateral lever of arms A, C
    l_f_m: float                      # longitudinal lever of arms A, C (rear)
    alpha: float                      # l_b / l_f
    thrust_coeff: np.ndarray          # per rotor: T_u or T_d [N/(RPS)^2]
    torque_coeff: np.ndarray          # per rotor, signed: +Q_u upper, -Q_d lower [N m/(RPS)^2]
    speed_min_rps: np.ndarray         # eq. 1, per rotor
    speed_max_rps: np.ndarray
    motor_time_constant_s: float
    battery_voltage_points_v: tuple[float, float]    # (low, nominal)
    battery_gain_points: np.ndarray   # (2, 6): a(V) at (low, nominal): w^2 = a(V) * MV
    nominal_voltage_v: float
    hover_speed_rps: np.ndarray       # per rotor
    drag_coeff: np.ndarray            # (kx, ky, kz) [N/(m/s)^2]
    altitude_offset_m: float
    rotor_position_m: np.ndarray      # (6, 3) body FLU

    @property
    def l_b_m(self) -> float:
        return self.alpha * self.l_f_m

    def battery_gain(self, voltage_v: float) -> np.ndarray:
        """a(V) per rotor: actual (RPS)^2 per commanded MV, linear in V through the paper's points."""
        (v_low, v_nom), (a_low, a_nom) = self.battery_voltage_points_v, self.battery_gain_points
        gain = a_low + (voltage_v - v_low) / (v_nom - v_low) * (a_nom - a_low)
        return np.maximum(gain, 1e-3 * a_nom)  # a flat battery still turns the motors a little

    def hover_mv(self, voltage_v: float) -> np.ndarray:
        """Commanded MV [(RPS)^2] that holds the hover speeds at this battery voltage."""
        return self.hover_speed_rps**2 / self.battery_gain(voltage_v)

    def mv_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Eq. 1 speed limits as MV bounds [(RPS)^2] through the nominal-voltage battery map."""
        gain = self.battery_gain(self.nominal_voltage_v)
        return self.speed_min_rps**2 / gain, self.speed_max_rps**2 / gain

    def full_thrust_n(self, voltage_v: float) -> float:
        """Thrust [N] of all six rotors at their upper MV limit at this battery voltage [V]: the
        battery map turns the MV limit into a speed, capped at the eq. 1 speed limit
        (rotor_speed_range_rps); the yaw given up (max_thrust_n with no reserve)."""
        return float(self.thrust_coeff @ self.rotor_speed_range_rps(voltage_v)[1] ** 2)

    def rotor_speed_range_rps(self, voltage_v: float) -> tuple[np.ndarray, np.ndarray]:
        """(lowest, highest) actual speed [RPS] per rotor the ESCs reach at battery voltage
        ``voltage_v`` [V]: the MV bounds (mv_limits) through the battery map, within the eq. 1
        speed limits, as SixtonSimulator.speed_command_rps maps a command (the motors settled)."""
        _check_voltage(voltage_v)
        gain = self.battery_gain(voltage_v)
        return tuple(np.clip(np.sqrt(gain * mv), self.speed_min_rps, self.speed_max_rps) for mv in self.mv_limits())

    def max_thrust_n(self, voltage_v: float, yaw_torque_reserve_nm: float | None = 0.0) -> float:
        """The largest total thrust [N, body +z] the six rotors give at battery voltage
        ``voltage_v`` [V] while the attitude is held: zero roll and pitch torque.

        ``yaw_torque_reserve_nm`` [N m]: 0 holds the yaw too (zero yaw torque: the upper rotors'
        drag torque must cancel the lower ones', which caps the thrust below every rotor at its
        limit); r > 0 keeps any yaw torque in [-r, r] available with that thrust; None gives
        the yaw up (any yaw torque: for the Sixton, every rotor at its upper limit). The exact
        maximum of the linear programme over the six rotors' squared speeds (_max_thrust_allocation).
        ValueError (naming the field) if the rotors cannot give that yaw torque at all."""
        return float(self.thrust_coeff @ self.max_thrust_allocation(voltage_v, yaw_torque_reserve_nm) ** 2)

    def max_thrust_allocation(self, voltage_v: float, yaw_torque_reserve_nm: float | None = 0.0) -> np.ndarray:
        """The rotor speeds [RPS, rotors 1..6] of max_thrust_n (same arguments); with a reserve
        r > 0, the allocation of the two yaw torques +r and -r that lifts less."""
        if yaw_torque_reserve_nm is not None and not (
                isinstance(yaw_torque_reserve_nm, (int, float)) and not isinstance(yaw_torque_reserve_nm, bool)
                and math.isfinite(yaw_torque_reserve_nm) and yaw_torque_reserve_nm >= 0):
            raise ValueError(f"'yaw_torque_reserve_nm' must be None or a finite number >= 0 [N m], "
                             f"got {yaw_torque_reserve_nm!r}")
        low, high = (w * w for w in self.rotor_speed_range_rps(voltage_v))
        pos = self.rotor_position_m
        attitude_rows = np.vstack([pos[:, 1] * self.thrust_coeff, -pos[:, 0] * self.thrust_coeff])
        if yaw_torque_reserve_nm is None:
            best = _max_thrust_allocation(self.thrust_coeff, attitude_rows, np.zeros(2), low, high)
        else:
            rows = np.vstack([attitude_rows, self.torque_coeff])
            r = float(yaw_torque_reserve_nm)
            # the thrust reachable at yaw torque tau is concave in tau: at +r and -r it is
            # reachable at every torque between them
            candidates = [_max_thrust_allocation(self.thrust_coeff, rows, np.array([0.0, 0.0, tau]), low, high)
                          for tau in ((0.0,) if r == 0 else (r, -r))]
            if any(c is None for c in candidates):
                raise ValueError(f"'yaw_torque_reserve_nm' = {r} N m: more yaw torque than the rotors can give "
                                 f"at {voltage_v} V with the attitude held")
            best = min(candidates, key=lambda s: float(self.thrust_coeff @ s))
        if best is None:
            raise ValueError(f"no rotor speeds within their limits hold the attitude at {voltage_v} V")
        return np.sqrt(best)

    def dynamics_vector(self) -> np.ndarray:
        """The constants of the C dynamics (csrc/sixton_dynamics.h, sixton_params), in its order."""
        return np.concatenate([self.thrust_coeff, self.torque_coeff, self.rotor_position_m[:, 0],
                               self.rotor_position_m[:, 1], self.drag_coeff, self.inertia_kgm2,
                               [self.mass_kg, self.gravity_mps2, self.motor_time_constant_s]]).astype(np.float64)

    def perturbed(self, mass_scale: float = 1.0, inertia_scale: float = 1.0, thrust_scale: float = 1.0,
                  torque_scale: float = 1.0, motor_lag_scale: float = 1.0) -> VehicleParams:
        """Another vehicle of the same design: mass, inertias, every rotor's thrust and drag-torque
        coefficient and the motors' time constant times these factors [-], all else kept (the
        hover speeds, limits and battery map too: a heavier vehicle needs more than the nominal
        trim). Robustness campaigns fly these in the simulator; controllers keep the nominal one."""
        for name, value in (("mass_scale", mass_scale), ("inertia_scale", inertia_scale),
                            ("thrust_scale", thrust_scale), ("torque_scale", torque_scale),
                            ("motor_lag_scale", motor_lag_scale)):
            if not (math.isfinite(value) and value > 0):
                raise VehicleConfigError(f"'{name}' must be a finite number > 0, got {value}")
        return replace(self, mass_kg=self.mass_kg * mass_scale, inertia_kgm2=self.inertia_kgm2 * inertia_scale,
                       thrust_coeff=self.thrust_coeff * thrust_scale, torque_coeff=self.torque_coeff * torque_scale,
                       motor_time_constant_s=self.motor_time_constant_s * motor_lag_scale)

    @classmethod
    def from_yaml(cls, path: str | Path) -> VehicleParams:
        try:
            data = yaml.safe_load(Path(path).read_text())
        except OSError as exc:
            raise VehicleConfigError(f"cannot read vehicle constants {path}: {exc.strerror}") from None
        except yaml.YAMLError as exc:
            raise VehicleConfigError(f"vehicle constants {path} are not valid YAML: {exc}") from None
        if not isinstance(data, dict):
            raise VehicleConfigError(f"vehicle constants {path}: expected a mapping at the top level")
        return cls.from_dict(data)

    @classmethod
    def from_dict(cls, data: dict) -> VehicleParams:
        """Validate the YAML mapping and derive every dependent constant."""
        positive = ["mass_kg", "gravity_mps2", "arm_length_m", "inertia_kgm2.xx", "inertia_kgm2.yy",
                    "inertia_kgm2.zz", "rotors.hover_speed_upper_rpm", "rotors.hover_speed_lower_rpm",
                    "rotors.torque_to_thrust_m", "rotors.time_constant_s", "battery.nominal_voltage_v",
                    "battery.low_voltage_v", "battery.hover_mv_upper_at_nominal",
                    "battery.hover_mv_lower_at_nominal", "battery.hover_mv_upper_at_low",
                    "battery.hover_mv_lower_at_low", "air.max_climb_speed_mps",
                    "air.horizontal_to_vertical_drag"]
        v = {}
        for key in positive:
            v[key] = _number(data, key)
            if v[key] <= 0:
                raise VehicleConfigError(f"vehicle constant '{key}' must be > 0, got {v[key]}")
        share = _number(data, "rotors.hover_thrust_share_upper")
        if not 0 < share < 1:
            raise VehicleConfigError(f"'rotors.hover_thrust_share_upper' must be in (0, 1), got {share}")
        offset = _number(data, "sensors.altitude_offset_m")
        up_lim = np.array(_pair(data, "rotors.speed_limits_upper_rpm")) / 60.0
        lo_lim = np.array(_pair(data, "rotors.speed_limits_lower_rpm")) / 60.0
        hover_u, hover_d = v["rotors.hover_speed_upper_rpm"] / 60.0, v["rotors.hover_speed_lower_rpm"] / 60.0
        if not (up_lim[0] < hover_u < up_lim[1] and lo_lim[0] < hover_d < lo_lim[1]):
            raise VehicleConfigError("hover speeds must lie inside the rotor speed limits")
        v_nom, v_low = v["battery.nominal_voltage_v"], v["battery.low_voltage_v"]
        if not v_low < v_nom:
            raise VehicleConfigError(f"battery.low_voltage_v ({v_low}) must be below nominal ({v_nom})")

        m, g, L = v["mass_kg"], v["gravity_mps2"], v["arm_length_m"]
        weight_per_pair = m * g / 3.0
        t_u = share * weight_per_pair / hover_u**2
        t_d = (1 - share) * weight_per_pair / hover_d**2
        kappa = v["rotors.torque_to_thrust_m"]
        # yaw balance at hover: Q_u w_u^2 = Q_d w_d^2, with Q_u = kappa T_u
        q_u = kappa * t_u
        q_d = q_u * hover_u**2 / hover_d**2
        upper = UPPER
        thrust = np.where(upper, t_u, t_d)
        torque = np.where(upper, q_u, -q_d)
        speed_min = np.where(upper, up_lim[0], lo_lim[0])
        speed_max = np.where(upper, up_lim[1], lo_lim[1])
        hover = np.where(upper, hover_u, hover_d)
        a_nom = hover**2 / np.where(upper, v["battery.hover_mv_upper_at_nominal"],
                                    v["battery.hover_mv_lower_at_nominal"])
        a_low = hover**2 / np.where(upper, v["battery.hover_mv_upper_at_low"], v["battery.hover_mv_lower_at_low"])
        l_f, l_s, alpha = L / 2.0, L * math.sqrt(3.0) / 2.0, 2.0
        positions = np.array([[-l_f, -l_s, 0], [-l_f, -l_s, 0], [alpha * l_f, 0, 0], [alpha * l_f, 0, 0],
                              [-l_f, l_s, 0], [-l_f, l_s, 0]])
        max_thrust = float(thrust @ speed_max**2)
        if max_thrust <= m * g:
            raise VehicleConfigError("the rotors at their speed limits cannot lift the vehicle")
        k_z = (max_thrust - m * g) / v["air.max_climb_speed_mps"] ** 2
        k_xy = v["air.horizontal_to_vertical_drag"] * k_z
        return cls(mass_kg=m, gravity_mps2=g,
                   inertia_kgm2=np.array([v["inertia_kgm2.xx"], v["inertia_kgm2.yy"], v["inertia_kgm2.zz"]]),
                   l_s_m=l_s, l_f_m=l_f, alpha=alpha, thrust_coeff=thrust, torque_coeff=torque,
                   speed_min_rps=speed_min, speed_max_rps=speed_max,
                   motor_time_constant_s=v["rotors.time_constant_s"],
                   battery_voltage_points_v=(v_low, v_nom), battery_gain_points=np.vstack([a_low, a_nom]),
                   nominal_voltage_v=v_nom, hover_speed_rps=hover, drag_coeff=np.array([k_xy, k_xy, k_z]),
                   altitude_offset_m=offset, rotor_position_m=positions)


def _check_voltage(voltage_v) -> None:
    if isinstance(voltage_v, bool) or not isinstance(voltage_v, (int, float)) or not (
            math.isfinite(voltage_v) and voltage_v > 0):
        raise ValueError(f"'voltage_v' must be a finite number > 0 [V], got {voltage_v!r}")


def _max_thrust_allocation(thrust_coeff: np.ndarray, rows: np.ndarray, targets: np.ndarray, low: np.ndarray,
                           high: np.ndarray) -> np.ndarray | None:
    """argmax of thrust_coeff @ s over low <= s <= high with rows @ s = targets (s: the rotors'
    squared speeds [(RPS)^2]); None if no s meets them. By enumerating the basic solutions: a
    bounded feasible linear programme has an optimum at one, where len(targets) rotors are free
    and the others sit at a bound (at most 20 x 8 of them for six rotors and three rows)."""
    n, m = len(thrust_coeff), len(targets)
    scale = high                        # s = scale * z: every z in [low / high, 1], rows of unit size
    a = rows * scale
    norm = np.linalg.norm(a, axis=1)
    a, b = a / norm[:, None], targets / norm
    z_low, z_high = low / scale, np.ones(n)
    # every choice of bound for the non-basic rotors at once: one row per choice
    choices = np.array(list(itertools.product((False, True), repeat=n - m)))
    best, best_value, tol = None, -math.inf, 1e-9
    for basic in itertools.combinations(range(n), m):
        basic = list(basic)
        rest = [i for i in range(n) if i not in basic]
        a_basic = a[:, basic]
        if np.linalg.matrix_rank(a_basic) < m:
            continue
        z_rest = np.where(choices, z_high[rest], z_low[rest])                        # (choices, n - m)
        z_basic = np.linalg.solve(a_basic, (b[:, None] - a[:, rest] @ z_rest.T)).T   # (choices, m)
        ok = np.all((z_basic >= z_low[basic] - tol) & (z_basic <= z_high[basic] + tol), axis=1)
        for zb, zr in zip(z_basic[ok], z_rest[ok], strict=True):
            z = np.empty(n)
            z[basic], z[rest] = np.clip(zb, z_low[basic], z_high[basic]), zr
            value = float(thrust_coeff @ (scale * z))
            if value > best_value:
                best, best_value = scale * z, value
    return best


def feasible_tilt_rad(vehicle: VehicleParams, voltage_v: float, climb_rate_mps: float = 0.0,
                      vertical_accel_mps2: float = 0.0, yaw_torque_reserve_nm: float | None = 0.0) -> float | None:
    """The largest combined tilt [rad] (the thrust axis from the vertical: its cosine is
    cos(roll) cos(pitch), the thrust's vertical share) at which the rotors within their limits
    still lift the vehicle.

    The force balance along world z with the attitude held (zero roll and pitch torque; the yaw
    as ``yaw_torque_reserve_nm`` says, see VehicleParams.max_thrust_n: 0 holds it, None gives it
    up) at climb rate ``climb_rate_mps`` [m/s, up] and vertical acceleration
    ``vertical_accel_mps2`` [m/s^2, up; 0: a steady climb]:
    max thrust x cos(tilt) = m (g + a) + k_z v |v|.
    Assumes what the simulator models: the drag per world axis against the air-relative
    velocity (so the horizontal drag of a tilted flight takes none of the lift), no wind (with
    a vertical wind w, pass v - w), the motors settled at their commands (their lag not
    modelled), the battery map at ``voltage_v`` [V]. Only the largest tilt: a fast descent also
    has a smallest one (the rotors' minimum thrust), not computed here.

    Returns None where even level flight cannot give that lift; pi/2 where it needs none.
    """
    for name, value in (("climb_rate_mps", climb_rate_mps), ("vertical_accel_mps2", vertical_accel_mps2)):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ValueError(f"'{name}' must be a finite number, got {value!r}")
    lift_n = (vehicle.mass_kg * (vehicle.gravity_mps2 + vertical_accel_mps2)
              + vehicle.drag_coeff[2] * climb_rate_mps * abs(climb_rate_mps))
    cos_tilt = lift_n / vehicle.max_thrust_n(voltage_v, yaw_torque_reserve_nm)
    if cos_tilt > 1.0:
        return None
    return math.acos(max(cos_tilt, 0.0))


def default_params_path() -> Path:
    """The vehicle YAML installed with (or beside) this package."""
    here = Path(__file__).resolve().parent
    for candidate in (here.parent / "config", here.parents[3] / "share" / "sixton_core" / "config"):
        if (candidate / "sixton_vehicle.yaml").is_file():
            return candidate / "sixton_vehicle.yaml"
    from ament_index_python.packages import get_package_share_directory  # installed without sources

    return Path(get_package_share_directory("sixton_core")) / "config" / "sixton_vehicle.yaml"


def load_vehicle(path: str | Path = "") -> VehicleParams:
    """The vehicle constants of ``path``; "" for the installed config/sixton_vehicle.yaml."""
    return VehicleParams.from_yaml(path or default_params_path())


def quat_to_rotation(q: np.ndarray) -> np.ndarray:
    """Rotation matrix body->world of the unit quaternion q = [w, x, y, z]."""
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def euler_zyx(q: np.ndarray) -> tuple[float, float, float]:
    """(roll, pitch, yaw) [rad] of q = [w, x, y, z], ZYX convention; yaw in (-pi, pi]."""
    w, x, y, z = q
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


def quat_from_euler(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Unit quaternion [w, x, y, z] of ZYX Euler angles [rad]."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return np.array([cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                     cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy])


def euler_rates(roll: float, pitch: float, body_rates: np.ndarray) -> np.ndarray:
    """(roll_rate, pitch_rate, yaw_rate) [rad/s] of ZYX Euler angles from body rates p, q, r."""
    p, q, r = body_rates
    sr, cr, tp, cp = math.sin(roll), math.cos(roll), math.tan(pitch), math.cos(pitch)
    return np.array([p + (q * sr + r * cr) * tp, q * cr - r * sr, (q * sr + r * cr) / cp])


def rotor_forces(params: VehicleParams, rotor_speed_rps: np.ndarray) -> tuple[float, np.ndarray]:
    """Total thrust [N, body +z] and torque [N m, body FLU] of the six rotors (eq. 3 geometry)."""
    w2 = rotor_speed_rps * rotor_speed_rps
    forces = params.thrust_coeff * w2
    pos = params.rotor_position_m
    torque = np.array([pos[:, 1] @ forces, -(pos[:, 0] @ forces), params.torque_coeff @ w2])
    return float(forces.sum()), torque


def derivative(params: VehicleParams, x: np.ndarray, speed_cmd_rps: np.ndarray,
               wind_mps: np.ndarray) -> np.ndarray:
    """dx/dt of the 19-state nonlinear model for commanded rotor speeds and wind [m/s, world].

    Written out in scalars: it runs 40 times per 10 ms step, and numpy's per-call overhead on
    3-vectors would dominate (about 5x slower).
    """
    (_, _, _, vx, vy, vz, qw, qx, qy, qz, p, q, r, *w) = x.tolist()
    T = params.thrust_coeff.tolist()
    Q = params.torque_coeff.tolist()
    pos = params.rotor_position_m.tolist()
    w2 = [wi * wi for wi in w]
    forces = [t * s for t, s in zip(T, w2, strict=True)]
    thrust = sum(forces)
    tau_x = sum(pp[1] * f for pp, f in zip(pos, forces, strict=True))
    tau_y = -sum(pp[0] * f for pp, f in zip(pos, forces, strict=True))
    tau_z = sum(qq * s for qq, s in zip(Q, w2, strict=True))
    # third column of the rotation body -> world: direction of the thrust
    bx = 2 * (qx * qz + qw * qy)
    by = 2 * (qy * qz - qw * qx)
    bz = 1 - 2 * (qx * qx + qy * qy)
    wx, wy, wz = (float(v) for v in wind_mps)
    kx, ky, kz = params.drag_coeff.tolist()
    rx, ry, rz = vx - wx, vy - wy, vz - wz
    m = params.mass_kg
    ax = (bx * thrust - kx * rx * abs(rx)) / m
    ay = (by * thrust - ky * ry * abs(ry)) / m
    az = (bz * thrust - kz * rz * abs(rz)) / m - params.gravity_mps2
    Jx, Jy, Jz = params.inertia_kgm2.tolist()
    # J w_dot = tau - w x (J w)
    p_dot = (tau_x - (q * Jz * r - r * Jy * q)) / Jx
    q_dot = (tau_y - (r * Jx * p - p * Jz * r)) / Jy
    r_dot = (tau_z - (p * Jy * q - q * Jx * p)) / Jz
    tau_m = params.motor_time_constant_s
    cmd = speed_cmd_rps.tolist()
    return np.array([vx, vy, vz, ax, ay, az,
                     0.5 * (-qx * p - qy * q - qz * r), 0.5 * (qw * p + qy * r - qz * q),
                     0.5 * (qw * q + qz * p - qx * r), 0.5 * (qw * r + qx * q - qy * p),
                     p_dot, q_dot, r_dot, *[(c - wi) / tau_m for c, wi in zip(cmd, w, strict=True)]])


def linear_model(params: VehicleParams) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 3 at hover, continuous time: x = [phi, phi_dot, theta, theta_dot, psi, psi_dot, h, h_dot],
    input u~ = deviation of the actual rotor (RPS)^2 from hover. Returns (A, B), dx/dt = A x + B u~.
    """
    Jx, Jy, Jz = params.inertia_kgm2
    T, Q = params.thrust_coeff, params.torque_coeff
    y, xpos = params.rotor_position_m[:, 1], params.rotor_position_m[:, 0]
    A = np.zeros((8, 8))
    A[0, 1] = A[2, 3] = A[4, 5] = A[6, 7] = 1.0
    B = np.zeros((8, 6))
    B[1] = y * T / Jx           # eq. 3a: (J_x / l_s) phi_dd = T_u(u5 - u1) + T_d(u6 - u2)
    B[3] = -xpos * T / Jy       # eq. 3b: (J_y / l_f) theta_dd = T_u(u1 + u5 - alpha u3) + ...
    B[5] = Q / Jz               # eq. 3c: J_z psi_dd = Q_u(u1 + u3 + u5) - Q_d(u2 + u4 + u6)
    B[7] = T / params.mass_kg   # eq. 3d: m h_dd = T_u sum(upper) + T_d sum(lower) - m g
    return A, B
