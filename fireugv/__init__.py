"""fireugv: train and evaluate a firefighting ground robot in a PyBullet building.

Data flows one way: ``maps/*.yaml -> sim (world, sensors) -> mapping / perception -> observation ->
agent``. Importing the package is light: heavy dependencies load in the module that needs them.
"""

__version__ = "0.1.0"


def _register() -> None:
    """Register ``FireUGV-v0`` with Gymnasium (a string entry point: importing stays light)."""
    try:
        from gymnasium.envs.registration import register, registry
    except ImportError:  # gymnasium is a dependency; tolerate its absence for the bare tools
        return
    if "FireUGV-v0" not in registry:
        register(id="FireUGV-v0", entry_point="fireugv.env:FireUGVEnv", max_episode_steps=None)


_register()
