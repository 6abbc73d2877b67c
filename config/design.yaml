# Design specifications of every loop (thesis Ch. 5-6; docs/controller-design.md).
# `fflight design` derives the gains from these on the linearized Cond. One model and
# writes config/gains.yaml. Times in s, overshoot in %, angles in deg.
dq:                              # §5.1.1, Table 5.1 (L1258-L1269)
  short_period_poles: [[-0.899, 0.442], [-0.899, -0.442]]
  integrator_pole: -0.125
climb_rate:                      # §5.1.2 (L1338): 5 % settling about 15 s, overshoot < 5 %
  settling_time_s: 15.0
  max_overshoot_pct: 4.0
autothrust:                      # §5.1.3 (L1410-L1417): about 90 s, over-damped
  settling_time_s: 90.0
  max_overshoot_pct: 1.0
altitude:                        # §5.1.4 (L1476-L1501): about 30 s, overshoot < 5 %
  settling_time_s: 30.0
  max_overshoot_pct: 5.0
  pid_zero_lead: 1.2             # PID zero pair at 1.2 x the P loop's slowest complex pair (L1492)
dpdr:                            # §5.2.1 (L1563-L1600): LQR weights, mixing targets
  max_state_deg: 1.0             # Q = 1/max^2 on beta, p, r, phi (rad units)
  max_input_deg: 10.0            # R = 1/max^2 on aileron, rudder
  roll_per_sideslip: -5.0        # steady roll [deg] per deg of sideslip command
  dutch_roll_decay_rate_1_s: 1.4 # L1584 "damping ... 1.4", the pair's -Re(p) on Fig. 5.23a's pole map (docs K16)
  roll_observer_time_constant_s: 0.5  # the follower's roll disturbance observer: 7 aileron lags, fast against the
  roll_observer_washout_s: 20.0       # wake's step; washed out so the steady trim stays the law's (K18)
cross_track:                     # §5.2.2 (L1660-L1669) and the lateral PID (§6.1.3, L1919)
  velocity_settling_time_s: 10.0
  settling_time_s: 30.0
  max_overshoot_pct: 5.0
  pid_zero_lead: 1.2             # as for altitude (L1911)
formation:                       # §6.1.1 (L1799-L1818); the thesis' gain was 0.125 x the ultimate gain
  xi_settling_time_s: 120.0
  xi_max_overshoot_pct: 5.0
  xi_rate_time_s: 25.0           # relative-speed term of the xi loop (0: Eq. 5.15's P law, 166 s; docs K19)
allocation:                      # the wake's roll trim over aileron, sideslip and differential thrust: the least-thrust
                                 # trim at the filter's sideslip-limit point (docs/extremum-seeking.md S14)
  steady_aileron_travel_fraction: 0.3  # the steady aileron takes at most this share of its travel (6 of 20 deg);
                                       # the rest stays for gusts, the dither and manoeuvres
  diff_thrust_limit_fraction: 0.10     # |delta_T| <= 10 % of thrust (L2410)
