# The follower's receiver of the air-to-air link and its reaction to a lost link (docs/faults.md).
# Not from the thesis (it assumes a perfect link, L1779): chosen here. SI units, radians.
receiver:
  lost_after_s: 1.0               # newest accepted leader state older than this: link lost (ES off, retreat)
  recovered_after_s: 3.0          # ... and resumed once states kept it fresher for this long
  velocity_time_constant_s: 2.0   # low-pass of the dead-reckoning velocity (smooths gusts for long gaps)
  max_position_jump_m: 20.0       # an accepted position lies within this of where dead reckoning puts it,
  position_jump_growth_m_s: 5.0   # plus this much per second since the last accepted state
  limits:                         # plausible range of every other linked field; outside: rejected
    u_m_s: [100.0, 350.0]
    v_m_s: [-50.0, 50.0]
    w_m_s: [-50.0, 50.0]
    p_rad_s: [-1.0, 1.0]
    q_rad_s: [-1.0, 1.0]
    r_rad_s: [-1.0, 1.0]
    phi_rad: [-1.05, 1.05]        # 60 deg: beyond it the run counts as out of control anyway
    theta_rad: [-0.5, 0.5]
    psi_rad: [-6.3, 6.3]
    down_rate_m_s: [-50.0, 50.0]
    down_accel_m_s2: [-30.0, 30.0]
    airspeed_m_s: [100.0, 350.0]
    alpha_rad: [-0.5, 0.5]
    beta_rad: [-0.35, 0.35]
    elevator_rad: [-0.5, 0.5]
    aileron_rad: [-0.5, 0.5]
    rudder_rad: [-0.5, 0.5]
    thrust_n: [0.0, 400000.0]         # four engines of 70 kN at most (config/engine.yaml)
    diff_thrust_n: [-200000.0, 200000.0]
    fuel_flow_kg_s: [0.0, 10.0]
    lift_coefficient: [-0.5, 2.0]
retreat:
  safe_eta_b: 1.5                 # while the link is lost: |eta| >= this, outside the strong wake (Fig. 4.3)
  margin_b: 0.2                   # ... commanded this far beyond it, so the follower crosses it in bounded time
