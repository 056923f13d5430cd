#!/usr/bin/env python3
"""Build halfcar's WebAssembly packages as configured in wasm-pack.toml.

For every [[build]] entry this runs

    wasm-pack build --target T --out-dir D --out-name N --release \
        --no-opt --mode no-install <repo root>

(--out-dir is relative to the crate, which is the repository root), then,
if [wasm_opt] is enabled and a recent enough wasm-opt is found (the npm
package binaryen's node_modules/.bin/wasm-opt, else one on PATH), runs it
over the produced <out_name>_bg.wasm with the configured flags.

wasm-pack's own tool downloads are off (--mode no-install, --no-opt): the
matching wasm-bindgen CLI must already be on PATH, which scripts/setup.sh
(`make setup`) takes care of.

Then it assembles the served site, dist/site/ (what `make serve` serves;
git-ignored): www/ without the module sources, its page loading one app
bundle (bundle/app.js: www/js/app.js and everything it imports, wasm-bindgen's
glue included), which starts its workers from one worker bundle
(bundle/worker.js), one stylesheet (bundle/style.css: the page's stylesheets
in their order) and the wasm (pkg/halfcar_bg.wasm, preloaded). The bundles are
ES modules made by the single file's bundler (scripts/dist-bundle.mjs,
Rollup, `--format es`): the same sources in the same order, so the served
page runs what dist/halfcar.html runs. www/ itself stays the unbundled site
(the e2e tests serve it; edit-and-reload needs no build). `--site-only`
assembles dist/site/ from the current www/ without building the wasm.

With --wasm-test it instead runs the wasm test suite as configured in
[test]: wasm-pack test --node [--release] --mode no-install [args...].

Standard library only (Python >= 3.11 for tomllib).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path
from typing import NoReturn

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_CONFIG = ROOT / "wasm-pack.toml"

TARGETS = {"web", "no-modules", "nodejs", "bundler", "deno"}
PROFILE_FLAGS = {"release": ["--release"], "dev": ["--dev"], "profiling": ["--profiling"]}


def say(msg: str) -> None:
    print(f"build: {msg}", flush=True)


def fail(msg: str) -> NoReturn:
    print(f"build: error: {msg}", file=sys.stderr, flush=True)
    sys.exit(1)


# --------------------------------------------------------------------------
# configuration


def load_config(path: Path) -> dict:
    try:
        with path.open("rb") as f:
            cfg = tomllib.load(f)
    except FileNotFoundError:
        fail(f"{path} not found")
    except tomllib.TOMLDecodeError as e:
        fail(f"{path}: {e}")

    builds = cfg.get("build")
    if not isinstance(builds, list) or not builds:
        fail(f"{path}: needs at least one [[build]] table")
    seen = set()
    for i, b in enumerate(builds):
        where = f"{path.name}: [[build]] #{i + 1}"
        for key in ("name", "target", "out_dir"):
            if not isinstance(b.get(key), str) or not b[key]:
                fail(f"{where}: '{key}' must be a non-empty string")
        if b["name"] in seen:
            fail(f"{where}: duplicate name '{b['name']}'")
        seen.add(b["name"])
        if b["target"] not in TARGETS:
            fail(f"{where}: target '{b['target']}' is not one of {sorted(TARGETS)}")
        if Path(b["out_dir"]).is_absolute() or ".." in Path(b["out_dir"]).parts:
            fail(f"{where}: out_dir must be a path inside the repository")
        b.setdefault("out_name", "halfcar")
        b.setdefault("profile", "release")
        b.setdefault("args", [])
        if not isinstance(b["args"], list) or not all(isinstance(a, str) for a in b["args"]):
            fail(f"{where}: 'args' must be a list of strings")

    opt = cfg.setdefault("wasm_opt", {})
    opt.setdefault("enabled", False)
    opt.setdefault("min_version", 0)
    opt.setdefault("flags", ["-O"])

    test = cfg.setdefault("test", {})
    test.setdefault("node", True)
    test.setdefault("release", True)
    test.setdefault("args", [])
    return cfg


# --------------------------------------------------------------------------
# tool checks


def locked_wasm_bindgen_version() -> str | None:
    """The wasm-bindgen version pinned in Cargo.lock, if there is one."""
    lock = ROOT / "Cargo.lock"
    if not lock.exists():
        return None
    with lock.open("rb") as f:
        data = tomllib.load(f)
    versions = [p["version"] for p in data.get("package", []) if p.get("name") == "wasm-bindgen"]
    return versions[0] if versions else None


def installed_version(tool: str) -> str | None:
    """Second word of `tool --version` (e.g. 'wasm-bindgen 0.2.130')."""
    if not shutil.which(tool):
        return None
    try:
        out = subprocess.run([tool, "--version"], capture_output=True, text=True, timeout=30).stdout
    except (OSError, subprocess.SubprocessError):
        return None
    words = out.split()
    return words[1] if len(words) > 1 else None


def check_tools(dry_run: bool) -> None:
    problems = []
    if not shutil.which("wasm-pack"):
        problems.append("wasm-pack is not on PATH")
    want = locked_wasm_bindgen_version()
    have = installed_version("wasm-bindgen")
    if want is not None and have != want:
        problems.append(
            f"Cargo.lock wants wasm-bindgen {want} but PATH has {have or 'no wasm-bindgen'}"
        )
    for p in problems:
        if dry_run:
            say(f"warning: {p}")
        else:
            fail(f"{p}; run `make setup` (scripts/setup.sh) first")


def wasm_opt_version(path: str) -> int | None:
    """The version number that `wasm-opt --version` prints ('wasm-opt version 132 (...)')."""
    try:
        out = subprocess.run([path, "--version"], capture_output=True, text=True, timeout=60).stdout
    except (OSError, subprocess.SubprocessError):
        return None
    m = re.search(r"version\s+(\d+)", out)
    return int(m.group(1)) if m else None


def wasm_opt_binary(opt: dict) -> str | None:
    """Path of a usable wasm-opt, or None (with a notice saying why).

    The npm package `binaryen` (node_modules/.bin/wasm-opt: binaryen built to
    WebAssembly, run by Node.js; no native binary) comes first, then a
    wasm-opt on PATH; the first at least min_version is used."""
    candidates = [str(p) for p in [ROOT / "node_modules" / ".bin" / "wasm-opt"] if p.exists()]
    if shutil.which("wasm-opt"):
        candidates.append(shutil.which("wasm-opt"))
    if not candidates:
        say("wasm_opt.enabled but no wasm-opt (npm install --save-dev --save-exact binaryen, or on PATH): skipping wasm-opt")
        return None
    for path in candidates:
        version = wasm_opt_version(path)
        if version is not None and version >= int(opt["min_version"]):
            return path
        say(f"{path} is version {version or '?'} < {opt['min_version']}: not used")
    say("no recent enough wasm-opt: skipping wasm-opt")
    return None


# --------------------------------------------------------------------------
# commands


def run(cmd: list[str], dry_run: bool) -> None:
    print("+ " + shlex.join(cmd), flush=True)
    if dry_run:
        return
    rc = subprocess.run(cmd, cwd=ROOT).returncode
    if rc != 0:
        fail(f"command failed with exit code {rc}: {shlex.join(cmd)}")


def build_command(b: dict) -> list[str]:
    profile = b["profile"]
    cmd = [
        "wasm-pack", "build",
        "--target", b["target"],
        "--out-dir", b["out_dir"],
        "--out-name", b["out_name"],
        *PROFILE_FLAGS.get(profile, ["--profile", profile]),
        "--no-opt",
        "--mode", "no-install",
        *b["args"],
        str(ROOT),
    ]
    return cmd


def optimize(b: dict, opt: dict, wasm_opt: str, dry_run: bool) -> None:
    wasm = ROOT / b["out_dir"] / f"{b['out_name']}_bg.wasm"
    tmp = wasm.with_name(wasm.stem + ".opt.wasm")
    if not dry_run and not wasm.exists():
        fail(f"{wasm} was not produced")
    before = wasm.stat().st_size if wasm.exists() else 0
    run([wasm_opt, *opt["flags"], str(wasm), "-o", str(tmp)], dry_run)
    if not dry_run:
        os.replace(tmp, wasm)
        say(f"wasm-opt: {wasm.relative_to(ROOT)} {before} -> {wasm.stat().st_size} bytes")


def report(b: dict) -> None:
    out = ROOT / b["out_dir"]
    files = sorted(p for p in out.iterdir() if p.is_file() and p.suffix in (".js", ".wasm", ".ts"))
    sizes = ", ".join(f"{p.name} {p.stat().st_size} B" for p in files)
    say(f"{b['name']}: {out.relative_to(ROOT)}/ ({sizes})")


# --------------------------------------------------------------------------
# the served site

WWW = ROOT / "www"
SITE = ROOT / "dist" / "site"
MODULE_SCRIPT_RE = re.compile(r'<script\b[^>]*\btype="module"[^>]*\bsrc="([^"]+)"[^>]*>\s*</script>', re.I)
STYLESHEET_RE = re.compile(r'[ \t]*<link\b[^>]*\brel="stylesheet"[^>]*\bhref="([^"]+)"[^>]*>\n?', re.I)
WORKER_ENTRY = "js/worker.js"


def site(dry_run: bool) -> None:
    """dist/site/: www/ with one app bundle, one worker bundle and one stylesheet (see the top)."""
    page = (WWW / "index.html").read_text(encoding="utf-8")
    scripts = MODULE_SCRIPT_RE.findall(page)
    if len(scripts) != 1:
        fail(f"www/index.html: expected one <script type=\"module\" src=...>, found {len(scripts)}")
    sheets = STYLESHEET_RE.findall(page)
    if not sheets:
        fail("www/index.html has no <link rel=\"stylesheet\">")
    if shutil.which("node") is None:
        fail("node is not on PATH: the served site is bundled with Node.js (20+), `make setup-npm`")
    cmd = ["node", str(ROOT / "scripts" / "dist-bundle.mjs"), "--format", "es", "--licences", str(WWW / "vendor"),
           str(WWW / scripts[0]), str(WWW / WORKER_ENTRY)]
    print("+ " + shlex.join(cmd), flush=True)
    if dry_run:
        return
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    sys.stderr.write(p.stderr)
    if p.returncode != 0:
        fail(f"bundling failed (exit code {p.returncode})")
    app, worker = (b["code"] for b in json.loads(p.stdout)["bundles"])
    # The bundles sit where the sources did (one folder below the page), so the sources'
    # URLs relative to import.meta.url (../pkg/halfcar_bg.wasm, ./worker.js) stay right.
    css = "".join(f"/* {href} */\n{(WWW / href).read_text(encoding='utf-8')}\n" for href in sheets)
    first = STYLESHEET_RE.search(page)
    page = page[:first.start()] + '  <link rel="stylesheet" href="bundle/style.css">\n' + STYLESHEET_RE.sub("", page[first.start():])
    page = MODULE_SCRIPT_RE.sub(
        '<link rel="preload" href="pkg/halfcar_bg.wasm" as="fetch" type="application/wasm" crossorigin>\n'
        '  <script type="module" src="bundle/app.js"></script>', page)
    tmp = SITE.with_name(SITE.name + ".tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    shutil.copytree(WWW, tmp, ignore=shutil.ignore_patterns("js", "*.d.ts"))
    (tmp / "bundle").mkdir()
    (tmp / "bundle" / "app.js").write_text(app, encoding="utf-8")
    (tmp / "bundle" / "worker.js").write_text(worker, encoding="utf-8")
    (tmp / "bundle" / "style.css").write_text(css, encoding="utf-8")
    (tmp / "index.html").write_text(page, encoding="utf-8")
    shutil.rmtree(SITE, ignore_errors=True)
    os.replace(tmp, SITE)
    sizes = ", ".join(f"{f} {(SITE / 'bundle' / f).stat().st_size} B" for f in ("app.js", "worker.js", "style.css"))
    say(f"served site: {SITE.relative_to(ROOT)}/ (bundle/: {sizes})")


def wasm_test(cfg: dict, dry_run: bool) -> None:
    test = cfg["test"]
    if not test["node"]:
        fail("[test] node = false: only Node.js wasm tests are supported")
    cmd = ["wasm-pack", "test", "--node"]
    if test["release"]:
        cmd.append("--release")
    cmd += ["--mode", "no-install", str(ROOT), *test["args"]]
    run(cmd, dry_run)


def main() -> None:
    ap = argparse.ArgumentParser(
        description="Build halfcar's wasm packages as configured in wasm-pack.toml."
    )
    ap.add_argument("--config", type=Path, default=DEFAULT_CONFIG,
                    help="configuration file (default: %(default)s)")
    ap.add_argument("--only", action="append", metavar="NAME",
                    help="build only the [[build]] entry NAME (repeatable)")
    ap.add_argument("--list", action="store_true", help="list the configured builds and exit")
    ap.add_argument("--dry-run", action="store_true", help="print the commands, run nothing")
    ap.add_argument("--site-only", action="store_true",
                    help="only assemble the served site dist/site/ from www/ (no wasm build)")
    ap.add_argument("--wasm-test", action="store_true",
                    help="run the wasm tests as configured in [test] instead of building")
    args = ap.parse_args()

    if args.site_only:
        site(args.dry_run)
        return

    cfg = load_config(args.config)
    builds = cfg["build"]

    if args.list:
        for b in builds:
            print(f"{b['name']}: target={b['target']} out_dir={b['out_dir']} "
                  f"out_name={b['out_name']} profile={b['profile']}")
        return

    check_tools(args.dry_run)

    if args.wasm_test:
        wasm_test(cfg, args.dry_run)
        return

    if args.only:
        unknown = set(args.only) - {b["name"] for b in builds}
        if unknown:
            fail(f"no [[build]] named {', '.join(sorted(unknown))}")
        builds = [b for b in builds if b["name"] in args.only]

    opt = cfg["wasm_opt"]
    wasm_opt = wasm_opt_binary(opt) if opt["enabled"] else None

    for b in builds:
        say(f"{b['name']}: target {b['target']} -> {b['out_dir']}/{b['out_name']}.js")
        run(build_command(b), args.dry_run)
        if wasm_opt:
            optimize(b, opt, wasm_opt, args.dry_run)
        if not args.dry_run:
            report(b)

    if not args.dry_run and not (ROOT / "www" / "index.html").exists():
        say("warning: www/index.html does not exist yet")
    elif not args.only:
        site(args.dry_run)


if __name__ == "__main__":
    main()
