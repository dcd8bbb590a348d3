"""Time integration: compiled implicit integrator (fast path) and scipy reference."""

from railregen.gctuning import install_compile_policy

# fewer full garbage collections while numba compiles, for every simulation path (all of them
# import this package). Not in ``railregen/__init__``: that must not import numba, so that the
# console script's Ctrl-C handler (``railregen.cli``) is in place before the heavy imports
install_compile_policy()
