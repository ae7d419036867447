"""One campaign's identification, tables and identified rotor (pipeline.identify.campaign).

References: tables written by hand (the narrowest interval wins, the rotor file round trip);
the end-to-end test runs a whole rig campaign through the measurement side and recovers the
rig's ζ and μ.
"""






