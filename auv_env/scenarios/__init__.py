"""Scenarios: plant randomisation, stressors (mismatch, loads, thruster faults) and the named difficulty levels."""

from auv_env.scenarios.faults import ThrusterFaults, make_thruster_faults
from auv_env.scenarios.levels import LEVELS, STRESSOR_KEYS, TABLE, level_table, markdown_table
from auv_env.scenarios.loads import Loads, make_loads
from auv_env.scenarios.mismatch import Mismatch, make_mismatch

__all__ = ["LEVELS", "STRESSOR_KEYS", "TABLE", "Loads", "Mismatch", "ThrusterFaults", "level_table", "make_loads",
           "make_mismatch", "make_thruster_faults", "markdown_table"]
