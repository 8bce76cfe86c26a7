# Six motor commands in the paper's manipulated-variable units.
# header.stamp: stamp of the VehicleState this command answers (not the send time) [s], so
# stamp-to-arrival is the loop's end-to-end latency; header.frame_id: "" (not spatial).
std_msgs/Header header

# sequence of the VehicleState this command answers (lockstep pairs state and command on it) [-]
uint64 state_sequence

# the controller node that computed it (its node name): with a hot standby both controllers
# publish here and the simulator applies one source at a time (VehicleState.command_source) [-]
string source

# Commanded MV per rotor [(RPS)^2], index i = rotor i+1 in the order of the paper's eq. 3;
# positions in body FLU [m] (x forward, y left), as sixton_core/vehicle.py places them:
#   rotor 1 (upper) and 2 (lower): arm A, at x = -l_f (rear), y = -l_s (right);
#   rotor 3 (upper) and 4 (lower): arm B, at x = +l_b = +alpha*l_f (front), y = 0;
#   rotor 5 (upper) and 6 (lower): arm C, at x = -l_f (rear), y = +l_s (left).
# Upper rotors 1,3,5 and lower rotors 2,4,6 spin in opposite directions.
float64[6] mv
