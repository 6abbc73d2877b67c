# Extremum-seeking supervisor status for a tick (thesis §7.3): zone/mode, learned phases,
# gradient estimates, the estimated optimum and the objective.
std_msgs/Header header
uint64 tick
string mode                 # disengaged | approach | phase_sync | coarse | fine | optimum_hold |
                            # link_lost (stopped and retreating while the air-to-air link is lost) |
                            # severe_air (stopped and retreating in severe turbulence)
float64 phase_eta_rad       # learned plant lag of each axis at the dither frequency
float64 phase_zeta_rad
float64 gradient_eta        # demodulated objective gradient times half the dither amplitude in force:
float64 gradient_zeta       # (A_eta / 2) d(delta theta_w)/d(eta) [deg], likewise for zeta
float64 eta_hat_b           # estimated optimum [b]
float64 zeta_hat_b
float64 objective_deg       # minus the angle of attack the wake's lift saves (objective wake_lift), or
                            # delta theta_w = Theta - Theta_z (objective pitch) [deg]
float64 pitch_mean_deg      # one-period moving mean of the measured pitch
float64 dither_scale        # s_a: 1 phase_sync and coarse, fine_dither_scale fine, 0 otherwise
float64 gain_scale          # s_K: 1 coarse, fine_scale fine, 0 otherwise
