description: "Table 6.1 (L2091-L2108): 15 minutes at (2.0, 0), xi 10, light turbulence, rudder and differential-thrust filters (delta_T <= 10 %, L2141); recorded after 10 minutes of settling"
duration_s: 900.0
warmup_s: 600.0
seed: 1
turbulence: light
initial: {xi_b: 10.0, eta_b: 2.0, zeta_b: 0.0}
complementary_filter: {mode: rudder_thrust, diff_thrust_limit_fraction: 0.10}
