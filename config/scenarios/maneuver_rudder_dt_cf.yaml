description: "from the outer wake (eta 3, zeta 1) to (1, 0) at xi 10, aileron -> rudder -> differential thrust filter, delta_T <= 25 % (Figs. 6.26-6.27, L2068-L2079)"
duration_s: 900.0
seed: 1
turbulence: none
initial: {xi_b: 10.0, eta_b: 3.0, zeta_b: 1.0}
commands:
  - {time_s: 10.0, xi_b: 10.0, eta_b: 1.0, zeta_b: 0.0}
complementary_filter: {mode: rudder_thrust, diff_thrust_limit_fraction: 0.25}
