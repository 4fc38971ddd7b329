"""Readers (one module per input format) and writers (one per output format)."""

from .load import load

__all__ = ["load"]
