description: "xi-hold's step: xi 10 -> 11 b at (1, 0) in still air, rudder and differential-thrust filters (Fig. 6.6, L1818)"
duration_s: 400.0
seed: 1
turbulence: none
warmup_s: 300.0
initial: {xi_b: 10.0, eta_b: 1.0, zeta_b: 0.0}
commands:
  - {time_s: 320.0, xi_b: 11.0, eta_b: 1.0, zeta_b: 0.0}
complementary_filter: {mode: rudder_thrust}
