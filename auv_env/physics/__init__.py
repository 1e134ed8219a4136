"""The plant: Eq. 3 (:mod:`.dynamics`), thrusters (:mod:`.thrusters`), disturbances and currents (:mod:`.disturbances`).

Nothing here knows about tasks, observations or rewards; every consumer (single env, vector env, NMPC,
virtual captive tests, identification) calls these functions.
"""
