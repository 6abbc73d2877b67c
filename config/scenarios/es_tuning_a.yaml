description: "E1b (L2299): tuning start 0.3 b from the optimum, at (eta, zeta) = (1.3, -0.3), no turbulence"
duration_s: 1200.0
seed: 1
turbulence: none
initial: {xi_b: 10.0, eta_b: 1.3, zeta_b: -0.3}
complementary_filter: {mode: rudder_thrust, diff_thrust_limit_fraction: 0.10, steady_aileron: allocated}
extremum_seeking: {enabled: true}
