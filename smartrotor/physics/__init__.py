"""The coupled actuator-flap-rotor analysis of Koratkar & Chopra (2000); knows no files.

``aero/`` (flap and blade aerodynamics), ``structure/`` (finite elements, piezo bender, blade),
``hinge`` (hinge moments, friction law), ``coupled`` (the coupled equations, eq. 32), ``solve/``
(finite elements in time, time marching), ``hubloads`` (force summation) and ``model`` (the entry
point ``predict(rotor, condition) -> Prediction``).  Inputs are a :class:`~smartrotor.config.Rotor`
and a test point; outputs are numbers in SI units.
"""

#: the switches of :class:`~smartrotor.physics.condition.Condition` (here, so that the command
#: line can list them without importing the model: ``smartrotor --help`` imports no numpy)
COUPLINGS = ("full", "none", "aero", "inertial")
FLAP_LOADS = ("full", "lift", "moment")
ENVIRONMENTS = ("hover", "vacuum")
