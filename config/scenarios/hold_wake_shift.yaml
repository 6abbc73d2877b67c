description: "K18: formation-hold at (1.02, 0), no ES, light turbulence; the wake moves 0.2 b down at 300 s (E5's step at the boundary)"
duration_s: 420.0
seed: 1
turbulence: light
initial: {xi_b: 10.0, eta_b: 1.02, zeta_b: 0.0}
commands:
  - {time_s: 0.0, xi_b: 10.0, eta_b: 1.02, zeta_b: 0.0}
complementary_filter: {mode: rudder_thrust, diff_thrust_limit_fraction: 0.10}
wake_shift: {time_s: 300.0, zeta_b: 0.2}
