"""The built-in pen sets: one TOML pen file each, installed as the package painterly_vec.pens."""
