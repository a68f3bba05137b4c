"""Named tables of tether materials and tether motors, looked up by name."""
