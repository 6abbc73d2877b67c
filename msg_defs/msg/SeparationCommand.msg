# Commanded follower separation, in wingspans (signs as Separation).
std_msgs/Header header
uint64 tick
float64 xi_b
float64 eta_b
float64 zeta_b
bool retreat                # leaving the strong wake (severe air): eta flown at formation-hold's retreat rate
