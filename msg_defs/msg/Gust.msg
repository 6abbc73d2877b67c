# von Karman turbulence acting on one aircraft (air motion, body axes; frame_id: the body frame).
std_msgs/Header header
uint64 tick
string aircraft
float64 u_m_s
float64 v_m_s
float64 w_m_s
float64 p_rad_s
float64 q_rad_s
float64 r_rad_s
