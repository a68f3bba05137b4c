"""Momentum-exchange throws: payload release, aiming, error analysis, Monte Carlo and sizing."""
