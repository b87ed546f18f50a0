"""Mechanism models and their design problems (one module per mechanism; shared models apart)."""
