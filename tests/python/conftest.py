import os

import numpy as np
import pytest

ROOT = os.environ.get("CPOSE_SOURCE_DIR") or os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.fixture
def rng():
    """A fresh seeded generator per test: results do not depend on test order."""
    return np.random.default_rng(20261212)


@pytest.fixture
def data_dir():
    return os.path.join(ROOT, "data")
