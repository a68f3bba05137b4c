"""The orbit and its environment: Keplerian orbits and elements, propagation, reference
frames, the Earth's shadow and the central-body constants."""
