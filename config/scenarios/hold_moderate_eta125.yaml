description: "Tables 6.1 and 6.2 (L2091-L2128): 15 minutes at (1.25, 0), xi 10, moderate turbulence, rudder and differential-thrust filters (delta_T <= 10 %, L2141); recorded after 10 minutes of settling"
duration_s: 900.0
warmup_s: 600.0
seed: 1
turbulence: moderate
initial: {xi_b: 10.0, eta_b: 1.25, zeta_b: 0.0}
complementary_filter: {mode: rudder_thrust, diff_thrust_limit_fraction: 0.10}
