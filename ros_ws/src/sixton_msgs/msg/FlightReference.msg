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

# Where the shaped reference goes next if the set-point stays (the shaper's plan, ReferenceShaper.plan),
# row-major M x 8: per period after 1..M more periods of plan_period_s, the values roll, pitch, yaw
# (wrapped to (-pi, pi]), altitude [rad, rad, rad, m], then their rates [rad/s, rad/s, rad/s, m/s];
# empty (M = 0) without a plan. The MPC reads roll and pitch as its stage references (tilt_preview).
# One array followed by a float64: an empty double sequence serializes alike in every CDR writer.
float64[] plan               # M x 8, as above [rad, m, rad/s, m/s]
float64 plan_period_s        # spacing of the plan's rows [s]; 0 without a plan
