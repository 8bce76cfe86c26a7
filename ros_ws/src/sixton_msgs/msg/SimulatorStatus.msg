# Health of the simulator node, published at 1 Hz and on every change.
# header.stamp: simulation time [s]; header.frame_id: "".
std_msgs/Header header

string mode                        # "realtime" or "lockstep" [-]
uint64 steps                       # 10 ms steps integrated since start [-]
uint64 commands_accepted           # valid motor commands received, a hot standby's included [-]
uint64 commands_rejected           # motor commands ignored (NaN/inf, wrong length, out of range) [-]
string last_rejection_reason       # why the last command was ignored; "" if none [-]
bool command_timeout_active        # true while no fresh command arrived and the safe behaviour applies [-]
float64 command_age                # simulation time since the last accepted command [s]
uint64 deadline_misses             # steps taken before the command answering the previous state arrived [-]
float64 last_command_latency       # wall time from publishing a state to the arrival of its command [s]
float64 max_command_latency        # largest such latency since the last status message [s]
