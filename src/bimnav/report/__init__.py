"""Reporting: figures, explanations and the files a run writes."""

from .explain import explain

__all__ = ["explain"]
