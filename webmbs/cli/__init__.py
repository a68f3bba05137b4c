"""The ``webmbs`` command line, the demo, and the model-script convention."""
