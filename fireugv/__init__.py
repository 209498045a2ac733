"""fireugv: train and evaluate a firefighting ground robot in a PyBullet building.

Data flows one way: ``maps/*.yaml -> sim (world, sensors) -> mapping / perception -> observation ->
agent``. Importing the package is light: heavy dependencies load in the module that needs them.
"""

__version__ = "0.1.0"
