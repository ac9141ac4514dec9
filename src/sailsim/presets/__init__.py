"""Presets for the paper's cases, shipped as package data (one TOML file each)."""
