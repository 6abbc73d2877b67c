# Follower separation from the leader in the leader's track frame, in wingspans:
# xi > 0 behind, eta > 0 to starboard, zeta > 0 below. *_eff: wake-displaced (Eq. 3.15).
std_msgs/Header header
uint64 tick
float64 xi_b
float64 eta_b
float64 zeta_b
float64 xi_eff_b
float64 eta_eff_b
float64 zeta_eff_b
float64 time_separation_s
