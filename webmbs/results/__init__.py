"""A run's results: the labelled series, the outputs the engine records, and measurements
on them."""
