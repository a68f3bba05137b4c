"""Figures: headless matplotlib plots of runs and studies."""
