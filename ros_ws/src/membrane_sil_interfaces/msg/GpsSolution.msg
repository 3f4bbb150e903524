# GPS receiver navigation solution, on /sensors/gps.

uint8 NO_FIX=0
uint8 FIX=1

# stamp: GPS measurement time. frame_id: frame of position/velocity ("eci").
std_msgs/Header header

uint8 fix_status

# Antenna (≈ CM) position, m, and velocity, m/s, in header.frame_id.
geometry_msgs/Point position
geometry_msgs/Vector3 velocity

# 1-sigma position and velocity accuracy, m and m/s.
float64 position_sigma_m
float64 velocity_sigma_mps
