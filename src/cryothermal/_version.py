"""The package version (no imports: the command line reads it without loading the model)."""

__version__ = "0.1.0"
