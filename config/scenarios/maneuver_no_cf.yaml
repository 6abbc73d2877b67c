description: "Fig. 6.15-6.16 (L1951-L1962): from the outer wake (eta 3, zeta 1) to (1, 0) at xi 10, no complementary filter"
duration_s: 900.0
seed: 1
turbulence: none
initial: {xi_b: 10.0, eta_b: 3.0, zeta_b: 1.0}
commands:
  - {time_s: 10.0, xi_b: 10.0, eta_b: 1.0, zeta_b: 0.0}
complementary_filter: {mode: "off"}
