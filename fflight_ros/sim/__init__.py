"""Wiring: the model bundle from config/, scenarios and the in-process tick loop."""
