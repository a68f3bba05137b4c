"""Moved to :mod:`webmbs.engine.tension_law` (the tension-only law, symbolic and active set);
this name stays importable until the references to it elsewhere are updated."""

from webmbs.engine.tension_law import ActiveSetThreads

__all__ = ["ActiveSetThreads"]
