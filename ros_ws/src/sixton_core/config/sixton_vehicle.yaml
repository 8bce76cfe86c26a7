# Physical constants of the Sixton coaxial hexacopter: the one source of truth for the simulator
# and (through its linearisation) the MPC prediction model.
#
# Every number carries its provenance:
#   paper    - stated in the paper (embedded-mpc-for-space-applications)
#   derived  - computed from the paper's figures; how is said, and sixton_core.vehicle computes it
#              at load time, so it is not repeated here
#   assumed  - not in the paper; why the value is plausible for a vehicle of this size is said
#
# Geometry (FLU body frame, eq. 3): three arms at 120 degrees, arm length L from the centre.
# Arm B (rotors 3 upper, 4 lower) points forward at x = +l_b; arms A (1, 2) and C (5, 6) sit at
# x = -l_f, y = -l_s (A, right) and y = +l_s (C, left). With a symmetric Y, l_b = L,
# l_f = L/2, l_s = L*sqrt(3)/2. Positive FLU pitch is nose down, which the rear pairs (1,2),(5,6)
# produce, as eq. 3b says.
mass_kg: 2.5                  # assumed: a 3-arm coaxial frame of ~0.8 m span with 6 motors, ESCs and a 4S battery
gravity_mps2: 9.80665         # standard gravity
arm_length_m: 0.40            # assumed: L, centre to rotor axis; a 16-18" propeller fits at 120 degrees
# alpha = l_b / l_f is derived, not set: pitch balance at hover with equal trims on 1,3,5 and on
# 2,4,6 (the paper's hover figures) needs T(u1 + u5 - alpha u3) = 0, so alpha = 2, i.e. l_b = L.
inertia_kgm2:                 # assumed: diagonal, point masses of ~0.3 kg per motor pair at L plus a central body
  xx: 0.07
  yy: 0.07
  zz: 0.12

rotors:
  # Hover speeds of the paper ("actual propeller speed remain always ..."): paper.
  hover_speed_upper_rpm: 2218.0
  hover_speed_lower_rpm: 2183.0
  # Thrust split between the upper and the lower rotor of a pair at hover: assumed equal (the
  # paper gives only the sum implicitly, through the hover condition). T_u and T_d follow:
  # T_u w_u^2 = T_d w_d^2 = m g / 6 (derived).
  hover_thrust_share_upper: 0.5
  # Drag torque to thrust ratio Q/T of a propeller: assumed 0.016 m, typical of 15-18" props.
  # Q_u and Q_d follow from it (derived); the yaw balance Q_u w_u^2 = Q_d w_d^2 then holds at hover.
  torque_to_thrust_m: 0.016
  # Eq. 1 speed limits of the paper: upper 1400-2700 RPM, lower 1500-2900 RPM.
  speed_limits_upper_rpm: [1400.0, 2700.0]
  speed_limits_lower_rpm: [1500.0, 2900.0]
  # First-order lag of motor + ESC from command to speed: assumed 20 ms, usual for BLDC motors
  # of this size (10-40 ms).
  time_constant_s: 0.02

battery:
  # Commanded MV [(RPS)^2] to actual speed: w^2 = a(V) * MV, a linear in V through the two
  # points the paper gives (derived): at 14 V hover needs MV 1546 (upper) and 1362 (lower), at
  # 11.9 V 1651 and 1437, for the same actual speeds 2218 and 2183 RPM.
  nominal_voltage_v: 14.0                 # paper
  low_voltage_v: 11.9                     # paper
  hover_mv_upper_at_nominal: 1546.0       # paper, (RPS)^2
  hover_mv_lower_at_nominal: 1362.0       # paper, (RPS)^2
  hover_mv_upper_at_low: 1651.0           # paper, (RPS)^2
  hover_mv_lower_at_low: 1437.0           # paper, (RPS)^2

air:
  # Translational drag F = -k v_rel |v_rel| per world axis, v_rel = v - wind.
  # Vertical: k_z from the paper's maximum climb of 10 m/s at full thrust (derived:
  # k_z = (T_max - m g) / (10 m/s)^2, T_max at the eq. 1 upper limits).
  max_climb_speed_mps: 10.0               # paper
  # Horizontal: assumed half the vertical coefficient (smaller frontal than rotor-disc area).
  horizontal_to_vertical_drag: 0.5

sensors:
  altitude_offset_m: 0.10                 # paper: sensor on top of the landing gear, h = 0.10 m on the ground
