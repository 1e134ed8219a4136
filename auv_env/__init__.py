"""Gymnasium environments for the underactuated AUV of Hong et al. (2022).

Importing the package registers the environments::

    import gymnasium as gym
    import auv_env  # noqa: F401

    env = gym.make("auv_env/Waypoint-v1", coefficients="hong2022", perturbation=0.2)
    venv = gym.make_vec("auv_env/Waypoint-v1", num_envs=1024, vectorization_mode="vector_entry_point")

The physics lives in :mod:`auv_env.physics.dynamics` (Eq. 3, written once for floats, numpy and CasADi),
thrusters in :mod:`auv_env.physics.thrusters`, disturbances in :mod:`auv_env.physics.disturbances`, tasks in
:mod:`auv_env.tasks`, the composition in :mod:`auv_env.core`.
"""

from gymnasium.envs.registration import register, registry

from auv_env.physics.dynamics import STATE_NAMES, TAU_NAMES, rk4_step, state_derivative

#: The current ids -> (single-env class, vector-env class, max_episode_steps).
ENV_IDS = {
    "auv_env/Waypoint-v1": ("WaypointEnv", "WaypointVectorEnv", 300),
    "auv_env/PathFollowing-v1": ("PathFollowingEnv", "PathFollowingVectorEnv", 500),
    "auv_env/DepthHeading-v3": ("DepthHeadingEnv", "DepthHeadingVectorEnv", 600),
    "auv_env/StationKeeping-v2": ("StationKeepingEnv", "StationKeepingVectorEnv", 600),
}
#: StationKeeping's v1 reward (v2 added the approach score and gated the heading score by the position score).
STATION_KEEPING_V1_REWARD = {"approach_weight": 0.0, "heading_gated": False}
#: DepthHeading's v1 reward (v2 added the dense depth approach score).
DEPTH_HEADING_V1_REWARD = {"approach_weight": 0.0}
#: DepthHeading's v2 observation and integrator (v3 added the reference preview and integrates the relative velocity).
DEPTH_HEADING_V2_OBSERVATION = {"preview_times": (), "integrator": "adaptive"}
_FIXED_STEP = {"integrator": "fixed"}
#: Superseded ids -> (..., env keywords that reproduce them), still registered so that their published results
#: reproduce (see each env's Version History): v0 is v1 with the legacy fixed-step integrator; StationKeeping-v1
#: and DepthHeading-v1 are their v2 with the v1 reward; DepthHeading-v2 is v3 without the reference preview
#: and with the adaptive integrator.
LEGACY_IDS = {
    "auv_env/Waypoint-v0": (*ENV_IDS["auv_env/Waypoint-v1"], _FIXED_STEP),
    "auv_env/PathFollowing-v0": (*ENV_IDS["auv_env/PathFollowing-v1"], _FIXED_STEP),
    "auv_env/DepthHeading-v2": (*ENV_IDS["auv_env/DepthHeading-v3"], DEPTH_HEADING_V2_OBSERVATION),
    "auv_env/DepthHeading-v1": (*ENV_IDS["auv_env/DepthHeading-v3"],
                                {**DEPTH_HEADING_V2_OBSERVATION, **DEPTH_HEADING_V1_REWARD}),
    "auv_env/DepthHeading-v0": (*ENV_IDS["auv_env/DepthHeading-v3"],
                                {**DEPTH_HEADING_V2_OBSERVATION, **_FIXED_STEP, **DEPTH_HEADING_V1_REWARD}),
    "auv_env/StationKeeping-v1": (*ENV_IDS["auv_env/StationKeeping-v2"], STATION_KEEPING_V1_REWARD),
    "auv_env/StationKeeping-v0": (*ENV_IDS["auv_env/StationKeeping-v2"], {**_FIXED_STEP, **STATION_KEEPING_V1_REWARD}),
}

for _id, (_single, _vector, _steps, *_kwargs) in (*ENV_IDS.items(), *LEGACY_IDS.items()):
    if _id not in registry:
        register(
            id=_id,
            entry_point=f"auv_env.env:{_single}",
            vector_entry_point=f"auv_env.vector:{_vector}",
            max_episode_steps=_steps,
            kwargs=dict(_kwargs[0]) if _kwargs else {},
        )



def make(env_id: str, max_episode_steps: int | None = None, **kwargs):
    """``gymnasium.make`` that keeps Gymnasium's ``TimeLimit`` and the environment's own limit equal.

    The environment reports ``info["episode_metrics"]`` when it truncates at its own limit; this helper passes
    ``max_episode_steps`` to both, so a custom limit still delivers the metrics with the truncation.
    """
    import gymnasium

    if max_episode_steps is None:
        return gymnasium.make(env_id, **kwargs)
    return gymnasium.make(env_id, max_episode_steps=max_episode_steps, time_limit=max_episode_steps, **kwargs)


__all__ = ["ENV_IDS", "LEGACY_IDS", "STATE_NAMES", "TAU_NAMES", "make", "rk4_step", "state_derivative"]
