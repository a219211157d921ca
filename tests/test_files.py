"""files.yaml_text / yaml_data (libyaml) are OmegaConf's own YAML, byte for byte and value for value:
run records' checksums are sha256 of OmegaConf.to_yaml text, and old records must still verify."""

import math
from pathlib import Path

import pytest
from omegaconf import OmegaConf

from pba_bench import files

ROOT = Path(__file__).resolve().parents[1]
TRICKY = {"floats": [1e-05, 0.1, 1.0, -0.0, 1e300, math.inf, -math.inf], "ints": [0, -3, 2**40],
          "strings": ["1e-5", "1.0", "true", "no", "null", "~", "2026-12-15", "${env.state_potential}",
                      "a: b", "- x", "#x", "é", "", " lead", "x" * 300, "multi\nline", "'q'", '"d"'],
          "none": None, "nested": {"empty": {}, "list": [], "deep": {"k": [1, {"m": "n"}]}},
          "bools": [True, False]}


def test_yaml_text_is_omegaconfs_to_yaml_and_reads_back_as_omegaconf_reads_it():
    text = files.yaml_text(TRICKY)
    assert text == OmegaConf.to_yaml(OmegaConf.create(TRICKY))
    assert files.yaml_data(text) == OmegaConf.to_container(OmegaConf.create(text))
    assert files.yaml_data(text) == TRICKY
    assert files.yaml_text(["a=1", "seed=0-9"]) == OmegaConf.to_yaml(OmegaConf.create(["a=1", "seed=0-9"]))


def _sample(pattern: str, every: int) -> list[Path]:
    return sorted(ROOT.glob(pattern))[::every]


RECORDS = (_sample("outputs/*/*/config.yaml", 10) + _sample("outputs/*/*/*/config.yaml", 400)
           + _sample("outputs/*/*/*/.hydra/config.yaml", 800) + _sample("outputs/*/*/*/.hydra/overrides.yaml", 800))


@pytest.mark.parametrize("path", RECORDS, ids=lambda p: str(p.relative_to(ROOT)))
def test_committed_records_dump_and_load_as_omegaconf_does(path):
    text = path.read_text()
    assert files.yaml_data(text) == OmegaConf.to_container(OmegaConf.create(text))
    assert files.yaml_text(files.yaml_data(text)) == OmegaConf.to_yaml(OmegaConf.create(text))


def test_yaml_data_reads_scalars_by_omegaconfs_rules_not_yaml_1_1s():
    # YAML 1.1 reads an unquoted 1e-5 as a string and 2026-12-15 as a date; OmegaConf as a float and a string
    text = "lr: 1e-5\nday: 2026-12-15\nbig: 3E+2\n"
    assert files.yaml_data(text) == OmegaConf.to_container(OmegaConf.create(text)) == {
        "lr": 1e-05, "day": "2026-12-15", "big": 300.0}
