# Surface and engine demand of one aircraft for a tick (before actuator and engine dynamics).
std_msgs/Header header
uint64 tick
string aircraft
float64 elevator_rad
float64 aileron_rad
float64 rudder_rad
float64 thrust_n
float64 diff_thrust_n
