"""The documentation lists every assumed preset value (docs stay in step with the presets)."""

from pathlib import Path

import yaml

from railregen.config.damper import PRESETS, preset_yaml

DOCS = Path(__file__).resolve().parents[3] / "docs"


def test_assumptions_page_lists_every_assumed_value():
    text = (DOCS / "assumptions.md").read_text()
    for name in PRESETS:
        prov = yaml.safe_load(preset_yaml(name))["provenance"]
        for field, why in prov.items():
            if why.startswith(("assumed", "numerical")):
                assert f"| {name} | `{field}` |" in text, f"{name}.{field} missing"
