# Trim requests (thesis §4.1, Table 4.1 L966-L974). Each condition fixes the quantities
# named (user units in the key); the airspeed is fixed.
airspeed_m_s: 236.0
flight_path: level               # flight-path angle zero; theta_equals_alpha: Eqs. 4.1-4.2 as printed (docs/model-choices.md A3)
conditions:
  1: {phi_deg: 0.0, beta_deg: 0.0, delta_a_deg: 0.0, delta_r_deg: 0.0, delta_T_kN: 0.0}  # 3-DOF
  2: {beta_deg: 1.0, delta_T_kN: 0.0}
  3: {delta_a_deg: 20.0, delta_T_kN: 0.0}
  4: {delta_a_deg: 20.0, delta_r_deg: 0.0}
# Follower in the wake (Figures 4.3-4.5, L994-L1027): which surfaces carry the wake's roll.
formation:
  aileron: {beta_deg: 0.0, delta_T_kN: 0.0}      # Fig. 4.3
  rudder: {delta_a_deg: 0.0, delta_T_kN: 0.0}    # Fig. 4.4
  thrust: {delta_a_deg: 0.0, delta_r_deg: 0.0}   # Fig. 4.5
