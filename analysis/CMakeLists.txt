# Simulation and empirical checks (see analysis/README in the simulation issue).
