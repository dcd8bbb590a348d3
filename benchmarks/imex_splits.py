"""Where the IMEX pairs leave the wheelset mode: numerical damping and frequency error of each
pair on the undamped oscillator, with the oscillator's stiffness (the wheel–rail contact's)
in the explicit part, in the implicit part, or shared (issue 12, docs/validation.md §5).

The vertical model's wheelsets ride on the Hertz contact at about 180 Hz, ``h·ω = 0.45, 0.57,
0.75`` at the steps 0.4, 0.5 and 0.667 ms. Per pair and split the script prints the numerical
damping ratio ``ζ_num = −ln|λ|/(hω)`` and the relative frequency error ``φ/(hω) − 1`` of one
step's amplification (:func:`railregen.solver.imex.split_oscillator_step`). Linear analysis,
no vehicle run: the measured wheelset errors it explains are in docs/validation.md §5. Prints
figures, asserts nothing. Run: ``python benchmarks/imex_splits.py``.
"""

import math

from railregen.solver.imex import SCHEMES, oscillator_errors, split_oscillator_step

WHEELSET_HZ = 180.0
STEPS_MS = (0.4, 0.5, 2.0 / 3.0)
SPLITS = (
    ("all explicit (today's partition)", 0.0, False),
    ("kinematics implicit, stiffness explicit", 0.0, True),
    ("kinematics and half the stiffness implicit", 0.5, True),
    ("kinematics and the contact stiffness implicit", 1.0, True),
)


def main():
    print(f"undamped oscillator at {WHEELSET_HZ:g} Hz (the wheelset on its contact); per step: "
          "zeta_num, frequency error")
    print("pair    split" + "".join(
        f" | h = {h:.3g} ms (h*w = {2e-3 * math.pi * WHEELSET_HZ * h:.2f})" for h in STEPS_MS))
    for scheme in ("ars343", "ars232"):
        for label, share, kin in SPLITS:
            cells = []
            for h in STEPS_MS:
                y = 2e-3 * math.pi * WHEELSET_HZ * h
                d, phi = oscillator_errors(split_oscillator_step(SCHEMES[scheme], y, share, kin))
                cells.append(f"{d / y:+.1e}, {100 * (phi / y - 1):+.2f} %")
            print(f"{scheme}  {label}: " + " | ".join(cells))


if __name__ == "__main__":
    main()
