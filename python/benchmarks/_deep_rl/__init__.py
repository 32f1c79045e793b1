"""The parts of ``deep_rl.py`` (the deep-RL baselines), one module per concern:

- ``games``: the games and their environments (``BatchParallelEnv``, ``Game``,
  greedy evaluation episodes);
- ``records``: a run's learning curve (``Curve``) and the records made from it;
- ``ppo``: skrl's IPPO (JAX) over the environments, trained and evaluated;
- ``rust``: SK-FACL and pure FACL through the command line (``skfacl train``);
- ``report``: the records' tables, the figure, atomic writes, versions.

``deep_rl.py`` beside this folder is the command that runs them.
"""
