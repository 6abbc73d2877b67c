"""Copies of the shipped config/ with one value changed, for the tests that run a variant."""
import shutil
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def config_with(directory: Path, filename: str, old: str, new: str) -> Path:
    """config/ copied to DIRECTORY/config with ``old`` replaced by ``new`` in ``filename`` (which must hold it)."""
    cfg = Path(directory) / "config"
    shutil.copytree(ROOT / "config", cfg)
    text = (cfg / filename).read_text()
    assert old in text, (filename, old)
    (cfg / filename).write_text(text.replace(old, new))
    return cfg


def air_data_sideslip_config(directory: Path) -> Path:
    """The shipped config with the sideslip blend off: the DPDR law on air-data sideslip (Eq. 5.21,
    docs/controller-design.md K17)."""
    return config_with(directory, "autopilot.yaml", "blend_time_constant_s: 5.0", "blend_time_constant_s: 0.0")
