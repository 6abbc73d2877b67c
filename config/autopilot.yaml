# Autopilot limits and the formation-hold / complementary-filter settings (thesis Ch. 5-6;
# §5.3, §6.2; docs/controller-design.md). The gains themselves are in gains.yaml (`fflight design`).
limits:                            # values the thesis does not print (docs/controller-design.md K6)
  zddot_command_max_m_s2: 2.0      # normal-acceleration command
  zdot_command_max_m_s: 5.0        # climb-rate command
  roll_command_max_deg: 25.0       # bank command of the cross-track loop
sideslip:                          # the DPDR law's sideslip (docs/controller-design.md K17)
  blend_time_constant_s: 5.0       # air data below 1/tau, inertial above; 0: air data alone (Eq. 5.21)
formation:
  xi_command_rate_m_s: 1.0         # command rate limiters outside the loops (zeta, eta: L1844, L1933; xi: not printed, the same)
  eta_command_rate_m_s: 1.0
  zeta_command_rate_m_s: 1.0
  eta_retreat_rate_m_s: 30.0       # ... and eta's while the command says retreat (severe air; docs/extremum-seeking.md S17)
  cross_track_rate_from: course    # y-dot from the ground course or the heading (Eq. 5.32 as printed); docs K15
  roll_observer: true              # roll-axis disturbance observer: cancels its fast part with aileron (K18)
complementary_filter:              # §6.2 (L1994-L2085); mode chosen per scenario
  aileron_to_rudder_time_constant_s: 60.0     # tau_1 (docs/controller-design.md K9)
  rudder_to_thrust_time_constant_s: 120.0     # tau_2
  rudder_gearing_sign: -1.0        # the rudder path must replace the aileron's roll (docs/controller-design.md K10; checked in tests)
  sideslip_limit_deg: 1.5          # L2029: the rudder share's saturation is set so that the steady
  sideslip_limit_eta_b: 1.0        # sideslip of the closed loop at this separation is the limit
  sideslip_limit_zeta_b: 0.0       # (the thesis' optimum, where it saturates; docs K11)
