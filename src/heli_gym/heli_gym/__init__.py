"""Gymnasium environments of the X-Cell 60 (ROS-free), registered on import:
``heli_gym/Hover-v0`` (hold a point in the air), ``heli_gym/Setpoint-v0`` (random
steps of position and heading) and ``heli_gym/Track-v0`` (follow a target flying random
waypoints at speed), each also as a natively batched vector env
(``gymnasium.make_vec(..., vectorization_mode="vector_entry_point")``). docs/gym.md has
the observation, action, reward and options."""
import gymnasium

for _name, _task in (('Hover-v0', 'hover'), ('Setpoint-v0', 'setpoint'), ('Track-v0', 'track')):
    _id = f'heli_gym/{_name}'
    if _id not in gymnasium.registry:
        gymnasium.register(_id, entry_point='heli_gym.env:HeliEnv',
                           vector_entry_point='heli_gym.vector:HeliVectorEnv',
                           kwargs={'task': _task})


def checked_id(env_id) -> str:
    """``env_id`` when it is one of the ids above; ValueError naming them otherwise."""
    ids = [k for k in gymnasium.registry if k.startswith('heli_gym/')]
    if env_id not in ids:
        raise ValueError(f'unknown environment {env_id!r:.60}: one of {", ".join(ids)}')
    return env_id
