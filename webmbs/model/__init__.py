"""The model records: point masses and rigid bodies, tethers and their attitude, the MMET,
reels and length profiles, point-mass networks, robots and events (frozen, validated)."""
