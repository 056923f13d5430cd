#!/usr/bin/env python3
"""Check Cargo.toml's `rust-version` against the crates it builds with.

The declared minimum must not be below any locked dependency's own
`rust-version` (all targets, dev-dependencies included): a promise cargo
cannot keep is worse than none. Clippy's `incompatible_msrv` lint (in
`make lint`) checks this crate's own use of the standard library against
the same number; together they stand in for building with that old
toolchain, which this machine cannot fetch.

    python3 scripts/check_msrv.py      # exit 1 with the offenders named
"""
import json
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def version(text):
    """`1.89` and `1.89.0` compare equal."""
    parts = [int(x) for x in text.split(".")]
    return tuple(parts + [0] * (3 - len(parts)))


def main():
    with open(ROOT / "Cargo.toml", "rb") as f:
        declared = tomllib.load(f)["package"].get("rust-version")
    if not declared:
        print("check_msrv: Cargo.toml declares no rust-version", file=sys.stderr)
        return 1
    meta = json.loads(
        subprocess.run(
            ["cargo", "metadata", "--format-version", "1", "--locked"],
            cwd=ROOT, check=True, capture_output=True, text=True,
        ).stdout
    )
    used = {node["id"] for node in meta["resolve"]["nodes"]}
    needs = [
        (p["rust_version"], p["name"], p["version"])
        for p in meta["packages"]
        if p["id"] in used and p.get("rust_version") and p["name"] != "halfcar"
    ]
    too_new = [n for n in needs if version(n[0]) > version(declared)]
    if too_new:
        for rv, name, ver in sorted(too_new, key=lambda n: version(n[0]), reverse=True):
            print(f"check_msrv: {name} {ver} needs Rust {rv} > rust-version {declared}", file=sys.stderr)
        return 1
    top = max(needs, key=lambda n: version(n[0]))
    print(f"check_msrv: rust-version {declared} covers {len(needs)} crates (highest: {top[1]} {top[2]}, {top[0]})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
