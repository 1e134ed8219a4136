"""Gymnasium environments for the underactuated AUV of Hong et al. (2022).

The physics lives in :mod:`auv_env.dynamics` (Eq. 3, written once for floats, numpy and CasADi);
thrusters in :mod:`auv_env.thrusters`.
"""

from auv_env.dynamics import STATE_NAMES, TAU_NAMES, rk4_step, state_derivative

__all__ = ["STATE_NAMES", "TAU_NAMES", "rk4_step", "state_derivative"]
