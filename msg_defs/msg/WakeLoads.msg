# Wake-induced coefficient increments on the follower, stability axes (Eq. 3.17-3.18).
std_msgs/Header header
uint64 tick
float64 delta_lift
float64 delta_drag
float64 delta_side_force
float64 delta_rolling_moment
float64 delta_pitching_moment
float64 delta_yawing_moment
