"""Navigation sensors, the onboard navigation solution and the controllers' navigation filter.

* :mod:`auv_env.sensing.navigation`: :class:`Navigation` (the ``navigation=`` stressor: DVL, depth, heading,
  gyro, USBL; per-episode errors and per-step noise) and :func:`make_navigation`.
* :mod:`auv_env.sensing.ekf`: :class:`NavigationFilter`, the EKF on the shared model that model-based
  controllers use to estimate the state from the measurements (see :mod:`agents.base`).

The filter is imported lazily (it needs CasADi) so the env's import stays light.
"""

from __future__ import annotations

from typing import Any

from auv_env.sensing.navigation import MEASUREMENT_NAMES, NAV_STATE_NAMES, PRESETS, Navigation, make_navigation

__all__ = ["MEASUREMENT_NAMES", "NAV_STATE_NAMES", "PRESETS", "FilterSettings", "Navigation", "NavigationFilter",
           "make_navigation"]


def __getattr__(name: str) -> Any:
    if name in ("NavigationFilter", "FilterSettings"):
        from auv_env.sensing import ekf

        return getattr(ekf, name)
    raise AttributeError(f"module 'auv_env.sensing' has no attribute {name!r}")
