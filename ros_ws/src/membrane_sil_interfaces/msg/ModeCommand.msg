# Mode command from ground_node to acs_node on /ground/mode_cmd. acs_node answers every
# command on /acs/mode_ack (accepted or rejected, with the reason); a rejected command changes nothing.

uint8 SAFE=0
uint8 NOMINAL=1
uint8 MANEUVER=2

uint8 TARGET_NONE=0
uint8 TARGET_ECI=1
uint8 TARGET_ORBIT=2
uint8 TARGET_LVLH=3
uint8 TARGET_GROUND_POINT=4

# stamp: sim time at which ground sent the command. frame_id: "" (unused).
std_msgs/Header header

# Unique per ground session; the acknowledgement carries it back.
uint32 command_id

# Requested mode (SAFE, NOMINAL or MANEUVER).
uint8 mode

# MANEUVER only: how the target spin-axis direction is given (TARGET_*).
uint8 target_frame

# Unit vector of the target spin-axis direction in target_frame (TARGET_ECI, TARGET_ORBIT, TARGET_LVLH).
geometry_msgs/Vector3 target_direction

# TARGET_GROUND_POINT: ground point (geodetic, deg and m) to reflect sunlight onto; the spin axis
# goes to the bisector of the sun and target directions.
float64 target_latitude_deg
float64 target_longitude_deg
float64 target_altitude_m

# Sim time (s since scenario start) at which acs_node executes the command (time-tagged command);
# a value <= 0 means at the first control step after receipt.
float64 execute_at_s
