# The simulated CAN bus (DESIGN.md §8, §9).
