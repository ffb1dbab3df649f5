"""The version of pushplan, in one place that every layer may import."""

from __future__ import annotations

__all__ = ["__version__"]

__version__ = "0.1.0"
