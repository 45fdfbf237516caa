"""Gymnasium environments of the e-puck simulator: importing this package registers
`EpuckSeek-v0` (env.py; `gymnasium.make_vec` gives its batched form, vector_env.py), and the fitness providers that evolve the controller's networks
live here too (fitness.py)."""
from gymnasium.envs.registration import register, registry

if "EpuckSeek-v0" not in registry:
    register(id="EpuckSeek-v0", entry_point="epuck_gym.env:EpuckSeekEnv",
             vector_entry_point="epuck_gym.vector_env:EpuckSeekVectorEnv")
