# Tick wiring shared by the in-process runner and the distributed nodes.
integration:
  exchange_rate_hz: 50.0     # topics exchanged once per tick (DESIGN)
  rk4_substeps: 1            # RK4 steps per tick: 0.02 s resolves every mode (|lambda| dt < 0.05)
