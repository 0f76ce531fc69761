from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def paper_values():
    return yaml.safe_load((ROOT / "reference" / "paper_values.yaml").read_text())
