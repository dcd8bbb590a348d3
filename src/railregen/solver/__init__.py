"""Time integration: compiled implicit integrator (fast path) and scipy reference."""
