"""Shared fixtures: short simulations reused by several tests (each costs seconds of CPU)."""
from __future__ import annotations

import functools

import pytest

from tailwalker.model.parameters import ModelParameters
from tailwalker.model.run import run
from tailwalker.model.command import FLAT_GAIT
from tailwalker.model.slope import SlopeProfile

#: Constant gait inside the paper's Table 2 ranges.
WALK = FLAT_GAIT


@functools.lru_cache(maxsize=None)
def walk(variant: str = "minimal", duration: float = 2.0, step: float = 1e-3, direction: float = 1.0,
         record: float = 0.01):
    """A cached flat-ground walking run."""
    params = ModelParameters().replace(solver={"variant": variant, "step_size": step, "record_step": record})
    return run(params, WALK, SlopeProfile.constant(0.0), duration, tail_direction=direction)


@pytest.fixture(scope="session")
def walking():
    return walk
