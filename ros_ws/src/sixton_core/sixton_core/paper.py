"""The paper's fixed figures that several packages, tests and benchmarks use (one home)."""
import math

# eq. 7: the set-point of every paper scenario [rad, rad, rad, m]
EQ7_SETPOINT = (math.pi / 12, -math.pi / 12, math.pi / 4, 5.0)
# the same as a reference of the MPC's state order [phi, phi_dot, theta, theta_dot, psi, psi_dot, h, h_dot]
EQ7_REFERENCE = (math.pi / 12, 0.0, -math.pi / 12, 0.0, math.pi / 4, 0.0, 5.0, 0.0)
