# What the controller did for one state: published every control step by the MPC and PID nodes.
# header.stamp: stamp of the VehicleState the step answered [s]; header.frame_id: "".
std_msgs/Header header

uint64 state_sequence          # sequence of the VehicleState this step answered [-]
string controller              # "mpc" or "pid" [-]
string source                  # the controller node's name (a hot standby publishes too) [-]
string solver                  # "gpad", "gpad_float", "osqp", or "" for the PID [-]

# Solver outcome (for the PID: always SOLVER_NONE)
uint8 SOLVER_NONE=0            # no QP was solved (PID, or failsafe)
uint8 SOLVER_SOLVED=1          # both termination tests met
uint8 SOLVER_MAX_ITERATIONS=2  # iteration cap hit; command comes from the averaged primal iterate, clipped to the hard limits
uint8 SOLVER_INFEASIBLE=3      # QP detected primal infeasible; failsafe command used
uint8 SOLVER_INVALID_INPUT=4   # NaN/inf or inconsistent data reached the solver; failsafe command used
uint8 SOLVER_SOLVED_INACCURATE=5  # tests met in the solver's working precision only, not certified (float, ill-conditioned QP); command used, clipped to the hard limits
uint8 solver_status

uint32 iterations              # solver iterations of this step [-]
uint32 polish_steps            # working-row changes of GPAD's exact finish in this step (0: none, OSQP, PID) [-]
uint32 iteration_limit         # iteration cap in force [-]
uint32 iteration_bound         # GPAD iterations certified over the operating envelope (0: none, e.g. OSQP, PID, restart on; ITERATION_BOUND_SATURATED: beyond it) [-]
uint32 ITERATION_BOUND_SATURATED=2000000000  # iteration_bound when the certified bound exceeds this: no usable guarantee [-]
bool within_certified_envelope # this step's state, reference and disturbance lie in that envelope [-]
float64 solve_time             # wall time of the solve call [s]
float64 compute_time           # wall time from the state's arrival to the command's publication [s]
float64 cost                   # QP objective 1/2 w'Hw + c'w at the returned point (dimensionless, scaled units) [-]
float64 constraint_violation   # max_i (G w - b)_i of the returned point, >= 0 (scaled units) [-]
float64 suboptimality_bound    # certified upper bound on cost - optimal cost of the returned point, from the duals (scaled units); -1: not certified (OSQP, PID, cap reached) [-]
float64 slack_attitude         # eps1, softening of the per-stage limits |phi|,|theta| <= pi/4, h >= 0 [rad or m]
float64 slack_terminal         # eps2, softening of the terminal-stage limits [rad or m]

bool saturated                 # a motor command was clipped to its hard limit [-]
bool failsafe_active           # true while the node commands its failsafe instead of its control law [-]
string failsafe_reason         # why (e.g. "state stale: 0.045 s old", "state has NaN in roll"); "" when inactive [-]
