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

# Where the shaped reference goes next if the set-point stays (the shaper's plan, ReferenceShaper.plan):
# its values and rates after 1..M more periods of plan_period_s; M = 0 (empty arrays) without a plan.
# The MPC reads roll and pitch as its stage references (parameter tilt_preview).
float64 plan_period_s        # spacing of the plan's samples [s]; 0 without a plan
float64[] plan_roll          # phi after 1..M periods [rad]
float64[] plan_pitch         # theta after 1..M periods [rad]
float64[] plan_yaw           # psi after 1..M periods, wrapped to (-pi, pi] [rad]
float64[] plan_altitude      # h after 1..M periods [m]
float64[] plan_roll_rate     # phi_dot after 1..M periods [rad/s]
float64[] plan_pitch_rate    # theta_dot after 1..M periods [rad/s]
float64[] plan_yaw_rate      # psi_dot after 1..M periods [rad/s]
float64[] plan_climb_rate    # h_dot after 1..M periods [m/s]
