"""Shared fixtures: the model bundle of the shipped config/ (loaded once)."""
import pytest

from fflight_ros.sim.setup import Models


@pytest.fixture(scope="session")
def models():
    return Models()


@pytest.fixture(scope="session")
def leader(models):
    return models.leader_trim
