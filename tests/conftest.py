"""Shared fixtures: the model bundle of the shipped config/ (loaded once)."""
import pytest

from fflight_ros.sim.setup import Models


@pytest.fixture(scope="session")
def models():
    return Models()


@pytest.fixture(scope="session")
def leader(models):
    return models.leader_trim


def pytest_configure(config):
    """ROS isolation for the whole session: a ROS domain no other run on this machine holds
    (kept locked until the session ends), discovery on localhost only, taken by every child."""
    import os

    from fflight_ros.nodes.launch import choose_domain
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    domain, lock = choose_domain()
    os.environ["ROS_DOMAIN_ID"] = str(domain)
    config._fflight_domain_lock = lock


def pytest_unconfigure(config):
    """What the session's node processes ended by a signal left in /dev/shm goes with it."""
    from fflight_ros.nodes.shm import remove_dead_files
    remove_dead_files()
