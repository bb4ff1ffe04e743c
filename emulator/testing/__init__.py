"""Hypothesis strategies for property tests of the board, the number formats and the law.

Import them in your own tests::

    from hypothesis import given
    from smc68k.emulator.testing import boards, joint_motions

    @given(boards().flatmap(lambda b: joint_motions(b)))
    def test_my_speed_filter(motion): ...

Three groups, one module each:

``emulator.testing.ports``
    :func:`boards`, :func:`encoder_counts`, :func:`joint_motions` (with :class:`Motion`),
    :func:`dac_codes`, :func:`drive_volts`.
``emulator.testing.words``
    :func:`ffp_words`, :func:`ieee32_words`, :func:`fixed_specs`, :func:`fixed_words`.
``emulator.testing.arm``
    :func:`arm_states`, :func:`speed_limits`, :func:`payloads`, :func:`arm_params`,
    :func:`eq37_arms`, :func:`eq37_firmwares`, :func:`disturbances`.

Several strategies and examples call numba kernels, whose first call in a process loads
(or compiles) them: run such tests with ``settings(deadline=None)``, as the project's own
profiles do (tests/conftest.py).

hypothesis belongs to the ``test`` extra: without it this import fails and says how to
install it.
"""
try:
    import hypothesis  # noqa: F401
except ImportError as exc:          # the message is the fix: name the extra
    raise ImportError("emulator.testing needs hypothesis, which comes with the test extra: "
                      "pip install smc68k[test]") from exc

from .arm import (JOINT_LIMIT_RAD, arm_params, arm_states, disturbances, eq37_arms,
                  eq37_firmwares, payloads, speed_limits)
from .ports import Motion, boards, dac_codes, drive_volts, encoder_counts, joint_motions
from .words import FFP_KINDS, IEEE32_KINDS, ffp_words, fixed_specs, fixed_words, ieee32_words

__all__ = ["boards", "encoder_counts", "joint_motions", "Motion", "dac_codes", "drive_volts",
           "ffp_words", "ieee32_words", "fixed_specs", "fixed_words", "FFP_KINDS",
           "IEEE32_KINDS", "arm_states", "speed_limits", "payloads", "arm_params", "eq37_arms",
           "eq37_firmwares", "disturbances", "JOINT_LIMIT_RAD"]
