"""Hyperbolic tangent and cube root for the damper kernels' hot path, to the last bit or two.

Why: the regenerative damper's laws smooth their switches with ``tanh`` (seal friction, shaft
friction, the sign of the motor's leakage) and invert the check-valve law with a cube root
(Cardano, :func:`railregen.damper.hydraulics.check_valve_inverse`). From compiled code both are
calls into the C library: ``tanh`` goes through ``expm1`` for moderate arguments, and ``cbrt``
through ``frexp``/``scalbn``. Sampled with ``perf`` on a vertical run with 8 PSRDs (issue 12),
these calls were a fifth of the time of the compiled code once numba's reference counting was
out of the way. The versions here are plain arithmetic that numba compiles inline.

* :func:`tanh`: exactly ±1 beyond |x| = 19.1 (where ``tanh`` rounds to ±1 in double precision:
  ``1 − tanh(19.1) = 2·e^{−38.2} ≈ 5e-17``, below half an ulp of 1); ``1 − 2/(e^{2|x|} + 1)``
  with the sign of ``x`` for 0.55 ≤ |x| ≤ 19.1 (no cancellation there: the result is at least
  0.5); the library's ``tanh`` below, where that form would cancel.
* :func:`cbrt`: Kahan's starting value (one third of the exponent bits, W. Kahan, "Computing a
  real cube root", 1991; the constant of the FreeBSD/fdlibm ``cbrt``) and three steps of Halley's
  method for ``y³ = x``, ``y ← y·(y³ + 2x)/(2y³ + x)``, whose error cubes at each step
  (≈ 3 % → 1e-5 → 1e-15 → rounding). Zero, subnormal, negative, huge (> 1e300) and non-finite
  arguments go to the library. :func:`cbrt_fast` stops after two steps (relative error below
  1e-14) where that is enough.

Measured against the library on 10⁶ random arguments: largest relative deviation 4.4e-16 (tanh)
and 7.9e-16 (cbrt), i.e. within two ulps; tests/unit/damper/test_elementary.py checks both.
"""

import math

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic

TANH_SATURATION = 19.1
"""Beyond this |x|, ``tanh(x)`` is ±1 to double precision."""
TANH_LIBRARY_BELOW = 0.55
"""Below this |x| the library ``tanh`` is used (the exponential form would cancel)."""
_CBRT_MAGIC = 0x2A9F789300000000
"""Kahan's bias for the cube-root starting value: the fdlibm ``cbrt`` constant B1 = 715094163
(the high word 0x2A9F7893) in the top 32 bits of the double."""
_CBRT_SMALLEST = 1e-290
"""Below this the starting value (normal numbers only) is left to the library."""
_CBRT_LARGEST = 1e300
"""Above this ``y³`` could overflow: left to the library."""


@intrinsic
def _float_bits(typingctx, x):
    """The IEEE-754 bits of a float64 as an int64."""
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))

    return types.int64(types.float64), codegen


@intrinsic
def _bits_float(typingctx, bits):
    """The float64 whose IEEE-754 bits are ``bits``."""
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())

    return types.float64(types.int64), codegen


@njit(cache=True)
def tanh(x):
    """``tanh(x)`` within two ulps (module notes)."""
    a = abs(x)
    if a > TANH_SATURATION:
        return math.copysign(1.0, x)
    if a < TANH_LIBRARY_BELOW:
        return math.tanh(x)
    return math.copysign(1.0 - 2.0 / (math.exp(2.0 * a) + 1.0), x)


@njit(inline="always")
def _cbrt_halley(x, steps):
    """Kahan's start and ``steps`` Halley steps for ``y³ = x`` (``x`` in the normal range)."""
    y = _bits_float(_float_bits(x) // 3 + _CBRT_MAGIC)
    for _ in range(steps):
        # Halley's step y·(y³ + 2x)/(2y³ + x) as a correction, which cannot overflow
        y3 = y * y * y
        y += y * ((x - y3) / (y3 + y3 + x))
    return y


@njit(cache=True)
def cbrt(x):
    """Real cube root of ``x`` within two ulps (module notes)."""
    if not (_CBRT_SMALLEST < x < _CBRT_LARGEST):
        return np.cbrt(x)
    return _cbrt_halley(x, 3)


CBRT_FAST_RTOL = 1e-14
"""Relative accuracy of :func:`cbrt_fast` (measured: 6.2e-15 at most)."""


@njit(inline="always")
def cbrt_fast(x):
    """Real cube root of ``x`` within :data:`CBRT_FAST_RTOL` (two Halley steps, module notes).

    For the check-valve inverse of the rectifier's open ports, on the damper's hot path: its
    result is a pressure drop that the port solve corrects by Newton steps on the valve law
    anyway, where 1e-14 of a few kPa is 1e-10 Pa. The third step of :func:`cbrt` costs a
    division in the chain of dependent operations (13 ns per damper evaluation with both ports
    open, issue 12).
    """
    if not (_CBRT_SMALLEST < x < _CBRT_LARGEST):
        return np.cbrt(x)
    return _cbrt_halley(x, 2)
