"""VehicleState from a simulator Measurement (no node): what sim_node publishes and what an
in-process flight records (sixton_orchestration/inprocess.py), from one function."""
from __future__ import annotations

from sixton_core import topics


def fill_vehicle_state(msg, m, sequence: int, command_source: str, command_sequence: int, command_mv):
    """VehicleState ``msg`` from Measurement ``m`` (simulator.py), state ``sequence`` [-], and the
    command the step that ended in it applied (its source, the state it answered, its MV
    [(RPS)^2]); returns it."""
    topics.set_stamp(msg.header.stamp, m.time_s)
    msg.header.frame_id = "world"
    msg.sequence = sequence
    msg.roll, msg.pitch, msg.yaw = m.roll, m.pitch, m.yaw
    msg.roll_rate, msg.pitch_rate, msg.yaw_rate = m.roll_rate, m.pitch_rate, m.yaw_rate
    msg.altitude, msg.climb_rate = m.altitude, m.climb_rate
    msg.position.x, msg.position.y, msg.position.z = (float(v) for v in m.position_m)
    msg.velocity.x, msg.velocity.y, msg.velocity.z = (float(v) for v in m.velocity_mps)
    q = m.orientation_wxyz
    msg.orientation.w, msg.orientation.x, msg.orientation.y, msg.orientation.z = (float(v) for v in q)
    w = m.body_rates_radps
    msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z = (float(v) for v in w)
    msg.rotor_speed_rpm = m.rotor_speed_rpm.tolist()
    msg.battery_voltage = m.battery_voltage_v
    msg.wind_velocity.x, msg.wind_velocity.y, msg.wind_velocity.z = (float(v) for v in m.wind_mps)
    msg.on_ground = m.on_ground
    msg.command_source, msg.command_sequence = command_source, command_sequence
    msg.command_mv = [float(v) for v in command_mv]
    return msg
