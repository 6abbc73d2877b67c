"""Configuration validation: every bad key or value is named."""
import shutil
from pathlib import Path

import pytest

from fflight_ros.config import ConfigError
from fflight_ros.sim.setup import Models

from configs import config_with

ROOT = Path(__file__).resolve().parents[1]


def test_each_file_is_read_once_for_a_run(monkeypatch):
    """One run's configuration (sim/setup.Configuration): every config file and the scenario read once,
    the components built from the typed bundle, never from the folder."""
    import fflight_ros.config
    import fflight_ros.sim.scenario
    from fflight_ros.sim.runner import Formation
    read = []
    original = fflight_ros.config.read_yaml

    def spy(path):
        read.append(Path(path).name)
        return original(path)

    monkeypatch.setattr(fflight_ros.config, "read_yaml", spy)
    monkeypatch.setattr(fflight_ros.sim.scenario, "read_yaml", spy)
    models = Models()
    Formation(models, models.config.scenario("es_nominal")).tick()
    shipped = sorted(p.name for p in (ROOT / "config").glob("*.yaml") if p.name != "design.yaml")
    assert sorted(read) == sorted([*shipped, "es_nominal.yaml"])


@pytest.mark.parametrize("filename, old, new, needle", [
    ("airframe.yaml", "  mass_kg:", "  massx_kg:", "unknown key 'massx_kg'"),
    ("airframe.yaml", "span_m: 59.7", "span_m: -59.7", "'span_m' = -59.7 out of range"),
    ("airframe.yaml", "span_m: 59.7", "span_m: wide", "'span_m' must be a number"),
    ("airframe.yaml", "model: thesis", "model: magic", "'model' = 'magic' unknown"),
    ("airframe.yaml", "mass:", "mass: [", "YAML syntax error"),
    ("atmosphere.yaml", "density_kg_m3: 0.30502", "", "missing key 'density_kg_m3'"),
    ("engine.yaml", "thrust_max_kN: 70.0", "thrust_max_kN: 1.0", "'thrust_min_kN' must be below"),
    ("wake.yaml", "core_radius_b: 0.03", "core_radius_b: 0.0", "'core_radius_b' = 0 out of range"),
    ("turbulence.yaml", "light: 0.06", "light: -0.06", "out of range"),
    ("sim.yaml", "exchange_rate_hz: 50.0", "exchange_rate_hz: 0.0", "'exchange_rate_hz' = 0 out of range"),
    ("trim.yaml", "beta_deg: 1.0", "betta_deg: 1.0", "unknown trim variable 'betta_deg'"),
])
def test_bad_config_is_named(tmp_path, filename, old, new, needle):
    cfg = config_with(tmp_path, filename, old, new)
    with pytest.raises(ConfigError, match=None) as info:
        Models(cfg)
    assert needle in str(info.value)
    assert str(cfg) in str(info.value) or filename == "trim.yaml"


def test_missing_file(tmp_path):
    cfg = tmp_path / "config"
    shutil.copytree(ROOT / "config", cfg)
    (cfg / "wake.yaml").unlink()
    with pytest.raises(ConfigError, match="wake.yaml: no such file"):
        Models(cfg)


def test_isa_option(tmp_path):
    cfg = config_with(tmp_path, "atmosphere.yaml", "density_model: calibrated", "density_model: isa")
    m = Models(cfg)
    assert m.atmosphere.rho == pytest.approx(0.30156, abs=1e-4)  # ISA at 12 192 m (docs/model-choices.md A1)
    assert m.leader_trim.alpha > Models().leader_trim.alpha  # thinner air, higher alpha (4.51 deg)


def test_share_dirs_without_an_ament_environment(monkeypatch):
    """No AMENT_PREFIX_PATH (a plain venv shell): the installed-prefix lookup falls back to this
    Python's prefix instead of failing (it once raised from inside the message codec)."""
    import sys
    from pathlib import Path

    from fflight_ros.config import share_dirs
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)
    assert share_dirs("fflight_ros") == [Path(sys.prefix) / "share" / "fflight_ros"]
