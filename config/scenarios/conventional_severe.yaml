description: "Table 5.2 (L1714-L1727): conventional controllers 15 minutes in severe turbulence; the leader is the isolated aircraft, the follower far outside the wake (eta 20)"
duration_s: 900.0
seed: 1
turbulence: severe
initial: {xi_b: 10.0, eta_b: 20.0, zeta_b: 0.0}
