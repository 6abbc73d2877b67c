# Truth state of one aircraft at a tick (SI units, radians). header.frame_id: "ned";
# body-axis quantities are in the aircraft's FRD body frame.
std_msgs/Header header
uint64 tick
string aircraft            # "leader" or "follower"
float64 north_m
float64 east_m
float64 down_m
float64 u_m_s              # body velocities
float64 v_m_s
float64 w_m_s
float64 p_rad_s            # body rates
float64 q_rad_s
float64 r_rad_s
float64 phi_rad            # Euler 3-2-1
float64 theta_rad
float64 psi_rad
float64 down_rate_m_s      # inertial vertical velocity and acceleration (down +)
float64 down_accel_m_s2
float64 airspeed_m_s       # air-relative (gusts included)
float64 alpha_rad
float64 beta_rad
float64 elevator_rad       # actual surface positions
float64 aileron_rad
float64 rudder_rad
float64 thrust_n           # actual total and differential thrust (starboard minus port)
float64 diff_thrust_n
float64 fuel_flow_kg_s
float64 lift_coefficient   # isolated-part stability-axis C_L (what the wake model takes)
