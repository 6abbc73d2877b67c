description: "from the outer wake (eta 3, zeta 1) to (1, 0) at xi 10, aileron -> rudder complementary filter (Figs. 6.21-6.22, L2020-L2036)"
duration_s: 900.0
seed: 1
turbulence: none
initial: {xi_b: 10.0, eta_b: 3.0, zeta_b: 1.0}
commands:
  - {time_s: 10.0, xi_b: 10.0, eta_b: 1.0, zeta_b: 0.0}
complementary_filter: {mode: rudder}
