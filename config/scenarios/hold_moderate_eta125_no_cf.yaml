description: "Table 6.2 (L2116-L2128): 15 minutes at (1.25, 0), xi 10, moderate turbulence, no complementary filter; recorded after 10 minutes of settling"
duration_s: 900.0
warmup_s: 600.0
seed: 1
turbulence: moderate
initial: {xi_b: 10.0, eta_b: 1.25, zeta_b: 0.0}
complementary_filter: {mode: "off"}
