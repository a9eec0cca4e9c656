"""The project's FMUs as the packer lists them in dist/fmus.json, written from the registry
(contact_system::FMUS in study/system/src/fmus.rs; `cosim list --fmus --json` gives the same
fields, test-only FMUs included): the Python tests read the list from there instead of
naming the FMUs again, so a new FMU of the paper's system is tested without editing them.
"""
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"
PACKER = "cargo run --release -q -p fmu-packer -- --out dist"


def paper_fmus():
    """The modelIdentifiers of the FMUs in dist/, in registry order.

    Read at collection time (the tests parametrize over it); a missing dist/fmus.json
    stops the collection with the command that writes it, rather than testing nothing.
    """
    path = DIST / "fmus.json"
    if not path.is_file():
        raise FileNotFoundError(f"{path} is missing: package the FMUs first with `{PACKER}` in {ROOT}")
    entries = json.loads(path.read_text())
    ids = [e["model_identifier"] for e in entries if e["role"] == "paper"]
    if not ids:
        raise ValueError(f"{path} lists no FMU of the paper's system")
    return ids
