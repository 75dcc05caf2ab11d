#!/usr/bin/env python3
"""Checks the workspace's declared minimum Rust version against Cargo.lock.

The toolchain here is newer than the declared `rust-version`, and no older one can be fetched,
so the version is checked from both sides without building with it: clippy's
`incompatible_msrv` lint (run by .ci/run) rejects std APIs stabilised after `rust-version`,
and this script rejects a locked dependency (dev-dependencies included: `cargo test` builds
them) whose own `rust-version` is newer. Exit 1 names the offenders.
"""
import json
import subprocess
import sys


def version(text):
    return tuple(int(part) for part in text.split("."))


meta = json.loads(
    subprocess.run(
        ["cargo", "metadata", "--format-version", "1", "--locked"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
)
members = set(meta["workspace_members"])
declared = {p["name"]: p["rust_version"] for p in meta["packages"] if p["id"] in members}
missing = [name for name, v in declared.items() if not v]
if missing:
    sys.exit(f"no rust-version declared for: {', '.join(sorted(missing))}")
floor = min(version(v) for v in declared.values())
newer = sorted(
    (version(p["rust_version"]), p["name"], p["version"])
    for p in meta["packages"]
    if p["id"] not in members and p.get("rust_version") and version(p["rust_version"]) > floor
)
if newer:
    lines = [f"  {name} {ver} needs Rust {'.'.join(map(str, v))}" for v, name, ver in newer]
    sys.exit(
        f"rust-version {'.'.join(map(str, floor))} is false: the lock has\n" + "\n".join(lines)
    )
print(f"rust-version {'.'.join(map(str, floor))}: every locked dependency builds with it")
