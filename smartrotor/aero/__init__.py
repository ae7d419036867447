"""Flapped-airfoil aerodynamics: Theodorsen constants and exact loads, indicial (Hariharan-Leishman) model, hover inflow."""
