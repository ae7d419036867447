"""Signal processing of test records: n/rev harmonics and damping from ring-downs.

Knows nothing of the physics.
"""
