"""Test records: readers (TDMS, LVM, CSV), campaign schema, calibration, QC, HDF5 store.

Knows nothing of the physics.
"""
