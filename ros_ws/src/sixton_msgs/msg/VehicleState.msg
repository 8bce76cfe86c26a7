# Full state of the Sixton as the simulator integrates it (published at 100 Hz).
# Frames follow REP-103: world = ENU (x east, y north, z up), body = FLU (x forward, y left, z up).
# header.stamp: simulation time of this state [s]; header.frame_id: "world".
std_msgs/Header header

# Counts states from 0 at simulator start; a motor command names the state it answers, which
# is how lockstep mode pairs each step with its command and how latency is measured.
uint64 sequence

# --- The MPC's state vector x = [phi, phi_dot, theta, theta_dot, psi, psi_dot, h, h_dot] ---
float64 roll             # phi, ZYX Euler angle about body x [rad]
float64 pitch            # theta, ZYX Euler angle about body y [rad]
float64 yaw              # psi, ZYX Euler angle about world z [rad], wrapped to (-pi, pi]
float64 roll_rate        # phi_dot, time derivative of the Euler angle phi [rad/s]
float64 pitch_rate       # theta_dot, time derivative of the Euler angle theta [rad/s]
float64 yaw_rate         # psi_dot, time derivative of the Euler angle psi [rad/s]
float64 altitude         # h, altitude sensor reading: body origin height + 0.10 m sensor offset [m]
float64 climb_rate       # h_dot, vertical velocity (world z) [m/s]

# --- Everything else the nonlinear simulator has ---
geometry_msgs/Point position             # body origin in world ENU [m]; z = 0 on the ground
geometry_msgs/Vector3 velocity           # body origin velocity in world ENU [m/s]
geometry_msgs/Quaternion orientation     # rotation body FLU -> world ENU [unit quaternion]
geometry_msgs/Vector3 angular_velocity   # body rates p, q, r in body FLU [rad/s]
float64[6] rotor_speed_rpm               # actual rotor speeds, rotors 1..6 in eq. 3 order [RPM]
float64 battery_voltage                  # battery voltage driving the motors [V]
geometry_msgs/Vector3 wind_velocity      # air velocity at the vehicle in world ENU (simulator truth, unknown to controllers) [m/s]
bool on_ground                           # true while the landing gear carries weight [-]

# the command the step that ended in this state applied: its controller node ("" before the
# first command and while the ESC fallback runs) [-], the state it answered (with sequence, its
# age in periods: the gap a controller loss leaves) [-], and its MV per rotor [(RPS)^2] (what a
# hot standby tracks: sixton_mpc's MpcController.track)
string command_source
uint64 command_sequence
float64[6] command_mv
