# Acknowledgement of one ModeCommand by acs_node, on /acs/mode_ack.

# stamp: sim time of the acknowledgement.
std_msgs/Header header

uint32 command_id
bool accepted

# Why it was rejected, or what was done ("queued for t=...", "executed").
string reason

# True once the command has taken effect; a time-tagged command is acknowledged twice:
# accepted on receipt (executed=false), then executed at its time (executed=true).
bool executed

# ACS mode after this acknowledgement (AcsStatus.MODE_*).
uint8 mode

# Index of the last control step the ACS had processed when it handled this (-1: none yet).
# With the command's receipt this lets a replay re-inject ground commands at the same point.
int64 received_after_step
