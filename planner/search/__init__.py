"""The search before the optimiser: routes across modes and aspects, time bounds, initial guesses."""
