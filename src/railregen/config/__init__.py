"""Validated configuration (pydantic models) and shipped presets."""
