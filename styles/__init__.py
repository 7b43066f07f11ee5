"""The built-in styles: one TOML file each, installed as the package painterly_vec.styles."""
