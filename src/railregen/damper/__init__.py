"""Damper models: conventional (linear, bilinear, Maxwell) and hydraulic–electric regenerative
(PSRD, seed 001 §2.1; HERD, seed 002 §2.2), their component laws and the compiled dispatch
that the rig and the vehicle models call (docs/model.md §2–3)."""
