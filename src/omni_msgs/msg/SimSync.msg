# Lockstep with the simulator (omni_sim: LockstepBarrier, the rule; LockstepClock, the clock).
# A client that wants the simulation to be the same run at any sim_speed sends this after
# it has reacted to the simulated time it was woken for:
#   client    its name (a node's, or a nodelet's);
#   until     simulated time up to which the simulator may run without hearing from it
#             again: it runs cycles t < until, and at t >= until waits for the next message;
#   published how many input messages (cmd_vel) the client has published so far, so that
#             the simulator waits until it has received them all before it goes on;
#   publisher the caller id its inputs come with: its process's node name, which for a
#             nodelet is its manager's. Empty: the same as client.
# A client that stays silent for `sync_timeout` seconds of wall time is dropped, with a
# warning, so that a dead client never hangs the simulation.
string client
time until
uint64 published
string publisher
