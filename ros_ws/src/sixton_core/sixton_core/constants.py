"""The loop's constants every package shares, each written once here."""

# the control and state period [s]: the paper's Ts (the simulator publishes at 100 Hz; the MPC is
# condensed and the PID discretised for it)
CONTROL_PERIOD_S = 0.01

# a controller's failsafe command, and the simulator's ESC fallback, as a fraction of the 14 V
# hover trim [-]: a slow level descent (less than hover on a full battery, so never a climb)
FAILSAFE_MV_SCALE = 0.97
