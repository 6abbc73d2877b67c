description: "Table 5.2 light with the gusts superimposed on the fed-back velocity and rate states (L916 read literally; docs/controller-design.md, Known deviations)"
duration_s: 900.0
seed: 1
turbulence: light
initial: {xi_b: 10.0, eta_b: 20.0, zeta_b: 0.0}
gust_injection: states
