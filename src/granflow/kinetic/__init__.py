"""Closed-form granular-gas models (paper section II)."""
