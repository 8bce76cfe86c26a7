# Attitude and altitude reference for the controllers (raw setpoint or slew-limited, shaped one).
# header.stamp: time at which this reference applies [s]; header.frame_id: "world".
std_msgs/Header header

float64 roll          # phi reference [rad]
float64 pitch         # theta reference [rad]
float64 yaw           # psi reference [rad]; the shaped reference's wrapped to (-pi, pi] (a set-point's may be any angle)
float64 altitude      # h reference, in the altitude sensor's convention (0.10 m on the ground) [m]
float64 roll_rate     # phi_dot reference [rad/s]
float64 pitch_rate    # theta_dot reference [rad/s]
float64 yaw_rate      # psi_dot reference [rad/s]
float64 climb_rate    # h_dot reference [m/s]
