# Plots and reports of simulated runs.
