#!/usr/bin/env python3
"""Assemble dist/halfcar.html: the whole calculator as one self-contained file.

    python3 scripts/build.py          # first: builds www/pkg (web) and the
                                      # no-modules package (wasm-pack.toml)
    python3 scripts/build_dist.py [--out FILE] [--no-check]

(`make dist` runs both.) The file opens by double-click (file://) with no
network and no server, and is generated from the www/ sources every time;
nothing in it is maintained by hand. It holds, in this order:

  <style>            www/style.css and the uPlot stylesheet (every
                     <link rel="stylesheet"> of www/index.html, inlined)
  the page body      www/index.html's markup; links to other files of the
                     site become plain text (the file has no neighbours)
  #halfcar-wasm      the wasm as base64 in an inert <script type="text/plain">
  #halfcar-glue      wasm-bindgen's `--target no-modules` glue, a classic
                     script that defines the global `wasm_bindgen`
  #halfcar-worker    the worker bundle (www/js/worker.js + batch-loop.js),
                     inert text: scripts/dist-embed.js prepends the glue's
                     text and starts classic workers from a Blob URL of it
  the app            scripts/dist-embed.js (window.HALFCAR_EMBED: the wasm
                     bytes and the worker factory that www/js/app.js uses when
                     present) followed by the app bundle

and a Content-Security-Policy <meta> that allows exactly these scripts (by
their SHA-256), WebAssembly compilation, Blob workers and inline styles, and
no request of any kind (default-src 'none', connect-src 'none').

The bundles are made by scripts/dist-bundle.mjs with Rollup (npm
@rollup/wasm-node, pinned in package-lock.json; its parser is WebAssembly,
no native binary): any well-formed graph of ES modules, each evaluated once
in dependency order, comments kept and nothing tree-shaken, so the bundle
reads as the sources. `../pkg/halfcar.js` becomes the no-modules glue's
global `wasm_bindgen` (the init function, with the exports as properties;
an import of a name the web glue does not export fails the build), and
`import.meta.url` (only on app.js's served-page path, which HALFCAR_EMBED
bypasses) becomes `location.href`. A vendored library's LICENSE goes at the
top of the bundle that contains it. What no bundler does stays here: the
page's stylesheets and scripts inlined, the CSP hashes, the embedded site
pages, the syntax check of each inlined script (as a classic script, in one
Node.js process) and the check that nothing outside the file is referenced.

Why Rollup, measured on this project (2 shared cores, alternating runs,
medians; `node --test tests/e2e/dist.test.mjs` passes with each):

                                 build_dist.py   make dist   dist/halfcar.html
  a lexer of our own (Python)       0.95 s        2.06 s       1 367 859 B
  Rollup 4.68.4                     1.03 s        2.17 s       1 381 272 B
  esbuild-wasm 0.28.2             3.9 x lexer   2.1 x lexer    1 341 888 B

(7 rounds at load 2.2-2.9; esbuild's ratios from 5 rounds of all three at
load 5-9, where Rollup was 1.6 x and 1.15 x.) esbuild-wasm compiles its
11 MB Go-built WebAssembly in every run (1.7 s to bundle, Rollup 0.8 s, the
lexer 0.55 s); Rollup is also the smaller install (3.6 MB against 14 MB)
and maps the glue to its global without a plugin. The lexer is 0.1 s faster
but fails on valid modules: of 17 module forms tried one at a time (all in
the corpus of tests/js/dist-bundle.test.mjs) it bundled 8 correctly,
refused 8 (a regular expression holding a quote after `)`, `i++ / 2`,
`export let`, `export default <expression>`, re-exports, destructuring
exports, cycles) and mis-bundled one silently (`export const a = 1, b = 2`
exported only `a`); Rollup and esbuild bundled all 17 as Node runs them.

Standard library only (Python >= 3.11 for tomllib), and Node.js 20+ with the
npm packages of package.json (`make dist` installs them).
"""

from __future__ import annotations

import argparse
import base64
import hashlib
import html
import json
import re
import shutil
import subprocess
import sys
import tomllib
from html.parser import HTMLParser
from pathlib import Path
from typing import NoReturn

ROOT = Path(__file__).resolve().parent.parent
WWW = ROOT / "www"
CONFIG = ROOT / "wasm-pack.toml"
EMBED_JS = ROOT / "scripts" / "dist-embed.js"
EMBED_CSS = ROOT / "scripts" / "dist-embed.css"  # the embedded pages' <details> (embed_site_pages)
BUNDLE_JS = ROOT / "scripts" / "dist-bundle.mjs"
VENDOR = WWW / "vendor"
# Licences of third-party data compiled into the wasm (no JS module carries them).
WASM_LICENCES = [VENDOR / "joe-kuo" / "LICENSE"]
DEFAULT_OUT = ROOT / "dist" / "halfcar.html"
WORKER_ENTRY = WWW / "js" / "worker.js"
# The wasm-bindgen module the sources import (the web build's output path).
GLUE_IMPORT = WWW / "pkg" / "halfcar.js"
GLUE_GLOBAL = "wasm_bindgen"


def say(msg: str) -> None:
    print(f"build_dist: {msg}", flush=True)


def fail(msg: str) -> NoReturn:
    print(f"build_dist: error: {msg}", file=sys.stderr, flush=True)
    sys.exit(1)


def rel(p: Path) -> str:
    try:
        return p.relative_to(ROOT).as_posix()
    except ValueError:
        return str(p)


# --------------------------------------------------------------------------
# the no-modules package


def no_modules_package() -> tuple[Path, Path]:
    """(glue .js, _bg.wasm) of the [[build]] with target no-modules."""
    try:
        with CONFIG.open("rb") as f:
            cfg = tomllib.load(f)
    except (OSError, tomllib.TOMLDecodeError) as e:
        fail(f"cannot read {rel(CONFIG)}: {e}")
    builds = [b for b in cfg.get("build", []) if b.get("target") == "no-modules"]
    if not builds:
        fail(f"{rel(CONFIG)} has no [[build]] with target = \"no-modules\"")
    b = builds[0]
    out = ROOT / b["out_dir"]
    name = b.get("out_name", "halfcar")
    glue, wasm = out / f"{name}.js", out / f"{name}_bg.wasm"
    for p in (glue, wasm):
        if not p.exists():
            fail(f"{rel(p)} does not exist: run `python3 scripts/build.py` (or `make dist`) first")
    return glue, wasm


# --------------------------------------------------------------------------
# the bundler


def node_binary() -> str:
    node = shutil.which("node")
    if not node:
        fail("node is not on PATH: the single-file build bundles the page's modules with Node.js (20+)")
    return node


def bundle(scripts: list[list[Path]]) -> list[str]:
    """One classic script per list of entry modules (evaluated in that order),
    by scripts/dist-bundle.mjs (Rollup): the glue import becomes the
    no-modules glue's global, a vendored library's LICENSE goes with it."""
    cmd = [node_binary(), str(BUNDLE_JS), "--global", f"{GLUE_IMPORT}={GLUE_GLOBAL}", "--licences", str(VENDOR),
           *("+".join(str(e) for e in entries) for entries in scripts)]
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    for line in r.stderr.splitlines():
        print(f"build_dist: {line}", file=sys.stderr, flush=True)
    if r.returncode != 0:
        fail(f"bundling failed ({rel(BUNDLE_JS)})")
    try:
        bundles = json.loads(r.stdout)["bundles"]
    except (ValueError, KeyError) as e:
        fail(f"{rel(BUNDLE_JS)} printed no bundles: {e}")
    if len(bundles) != len(scripts):
        fail(f"{rel(BUNDLE_JS)} returned {len(bundles)} bundles for {len(scripts)} scripts")
    return [b["code"].replace("\r\n", "\n") for b in bundles]


# --------------------------------------------------------------------------
# the page


def inline_script_text(code: str, what: str) -> str:
    """Text that can sit between <script> and </script> unchanged."""
    if re.search(r"</script|<!--", code, re.I):
        fail(f"{what} contains '</script' or '<!--' and cannot be inlined as it is")
    return code


def sha256_source(text: str) -> str:
    return "'sha256-" + base64.b64encode(hashlib.sha256(text.encode("utf-8")).digest()).decode("ascii") + "'"


STYLESHEET_RE = re.compile(r"<link\b[^>]*\brel=\"stylesheet\"[^>]*>\n?", re.I)
MODULE_SCRIPT_RE = re.compile(r"<script\b[^>]*\btype=\"module\"[^>]*>\s*</script>\n?", re.I)
CSP_META_RE = re.compile(r"[ \t]*<meta\b[^>]*http-equiv=\"Content-Security-Policy\"[^>]*>\n?", re.I)
SITE_LINK_RE = re.compile(r"<a\b(?P<before>[^>]*?)\shref=\"(?P<href>[^\"]*)\"(?P<after>[^>]*)>(?P<text>.*?)</a>", re.I | re.S)


def attr(tag: str, name: str) -> str | None:
    m = re.search(rf"\b{name}=\"([^\"]*)\"", tag, re.I)
    return html.unescape(m[1]) if m else None


def local_ref(value: str) -> bool:
    """A reference that needs nothing outside the file."""
    return value.startswith(("#", "data:", "blob:")) or value == ""


def stylesheet(path: Path) -> str:
    """A stylesheet's text, to be inlined in <style>: it may reference no other file."""
    css = path.read_text(encoding="utf-8").replace("\r\n", "\n")
    if re.search(r"@import|url\(\s*['\"]?(?!data:|#)", css, re.I):
        fail(f"{rel(path)} imports or references other files (url()/@import): cannot inline it")
    if re.search(r"</style", css, re.I):
        fail(f"{rel(path)} contains '</style'")
    return f"/* ---- {rel(path)} */\n{css.strip()}\n"


def inline_stylesheets(page: str) -> tuple[str, list[str]]:
    """Every <link rel="stylesheet"> of the page removed, and its text."""
    styles: list[str] = []

    def repl(m: re.Match) -> str:
        href = attr(m[0], "href")
        if not href or local_ref(href):
            fail(f"www/index.html: unexpected stylesheet link {m[0]!r}")
        styles.append(stylesheet(WWW / href))
        return ""

    return STYLESHEET_RE.sub(repl, page), styles




def embed_site_pages(page: str) -> str:
    """Links to the site's other pages (<a href="validation.html">, pages that
    the build put into www/) become plain text, and each page's body is
    embedded once, as a collapsed <details> after the paragraph that links
    to it (recursively: its own links are treated the same way). No hash
    link: the calculator reads the URL fragment as a config. A link to a page
    that does not exist, or to another site, is kept as text."""
    seen: set[str] = set()

    def doc_body(name: str) -> str:
        doc = (WWW / name).read_text(encoding="utf-8").replace("\r\n", "\n")
        if re.search(r"<script\b", doc, re.I):
            fail(f"www/{name} has scripts: cannot embed it")
        m = re.search(r"<body[^>]*>(.*)</body>", doc, re.S | re.I)
        title = re.search(r"<title>(.*?)</title>", doc, re.S | re.I)
        body = m[1] if m else doc
        # "back to the calculator": the reader is in it.
        body = re.sub(r"<p>\s*<a href=\"index\.html\">[^<]*</a>\s*</p>", "", body)
        body = re.sub(r"^\s*<h1>.*?</h1>", "", body, count=1, flags=re.S)  # it is the <summary>
        return title[1].strip() if title else name, body

    def process(text: str) -> str:
        for m in reversed(list(SITE_LINK_RE.finditer(text))):
            href = html.unescape(m["href"])
            if local_ref(href):
                continue
            label = html.unescape(re.sub("<[^>]+>", "", m["text"])).strip()
            target = WWW / href
            is_page = (not re.match(r"^[a-z][a-z0-9+.-]*:", href, re.I) and href.endswith(".html")
                       and href != "index.html" and target.is_file())
            if not is_page:
                say(f"link to {href!r} ({label!r}) is not part of the single file: kept as text")
                span = f"<span class=\"offline-ref\" title=\"{html.escape(href)}: not included in the single-file calculator\">{m['text']}</span>"
                text = text[: m.start()] + span + text[m.end():]
                continue
            first = href not in seen
            seen.add(href)
            hint = " (below)" if first else " (included in this file)"
            span = f"<span class=\"offline-ref\">{m['text']}{hint}</span>"
            block = ""
            if first:
                title, body = doc_body(href)
                say(f"link to {href!r} ({label!r}): page embedded")
                block = (f"\n<details class=\"offline-doc\" data-page=\"{html.escape(href)}\"><summary>{title}</summary>\n"
                         f"{process(body).strip()}\n</details>\n")
            at = text.find("</p>", m.end())
            at = m.end() if at < 0 else at + len("</p>")
            text = text[: m.start()] + span + text[m.end(): at] + block + text[at:]
        return text

    return process(page)


class RefCollector(HTMLParser):
    """Every src/href/action/poster/... attribute value of a document."""

    ATTRS = {"src", "href", "action", "formaction", "poster", "data", "srcset", "background", "manifest", "xlink:href", "style"}

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.refs: list[tuple[str, str, str]] = []

    def handle_starttag(self, tag, attrs):
        for k, v in attrs:
            if k in self.ATTRS and v is not None:
                self.refs.append((tag, k, v))

    handle_startendtag = handle_starttag


def external_refs(doc: str) -> list[str]:
    p = RefCollector()
    p.feed(doc)
    bad = [f"<{t} {k}=\"{v}\">" for t, k, v in p.refs if k != "style" and not local_ref(v)]
    # Stylesheet references (url(), @import) in <style> and style="".
    css = re.findall(r"<style\b[^>]*>(.*?)</style>", doc, re.S | re.I) + [v for _, k, v in p.refs if k == "style"]
    bad += [m[0] for c in css for m in re.finditer(r"@import[^;]*;?|url\(\s*['\"]?(?!data:|#)[^)]*\)", c)]
    return bad


# Compiles each text as a classic script (vm.Script: the goal of an inline
# <script>), runs none of them.
CHECK_JS = r"""
const vm = require('node:vm');
const scripts = JSON.parse(require('node:fs').readFileSync(0, 'utf8'));
for (const [name, text] of Object.entries(scripts)) {
  try {
    new vm.Script(text, { filename: name });
  } catch (e) {
    console.error(`${name}: ${String(e.stack).split('\n').slice(0, 6).join('\n')}`);
    process.exitCode = 1;
  }
}
"""


def check_scripts(scripts: dict[str, str]) -> None:
    """Each of `scripts` (name -> text) parses as a classic script (Node.js, one process)."""
    r = subprocess.run([node_binary(), "-e", CHECK_JS], input=json.dumps(scripts), capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"not a valid classic script:\n{r.stderr.strip()}")


def build(out: Path, check: bool) -> None:
    glue_path, wasm_path = no_modules_package()
    glue = glue_path.read_text(encoding="utf-8").replace("\r\n", "\n")
    if f"let {GLUE_GLOBAL} =" not in glue:
        fail(f"{rel(glue_path)} does not define `{GLUE_GLOBAL}`: is it wasm-bindgen's no-modules output?")
    wasm = wasm_path.read_bytes()

    page = (WWW / "index.html").read_text(encoding="utf-8").replace("\r\n", "\n")
    page = CSP_META_RE.sub("", page)  # the served page's policy; the file gets its own below
    entries = []
    for m in MODULE_SCRIPT_RE.finditer(page):
        src = attr(m[0], "src")
        if not src or local_ref(src) or re.match(r"^[a-z][a-z0-9+.-]*:", src, re.I):
            fail(f"www/index.html: cannot bundle {m[0].strip()!r} (a module script needs a relative src)")
        entries.append(WWW / src)
    if re.search(r"<script\b[^>]*\btype=\"module\"", MODULE_SCRIPT_RE.sub("", page), re.I):
        fail("www/index.html has an inline module script: not supported by the single-file build")
    if not entries:
        fail("www/index.html has no <script type=\"module\" src=...>")
    page = MODULE_SCRIPT_RE.sub("", page)
    if re.search(r"<script\b[^>]*\bsrc=", page, re.I):
        fail("www/index.html has a classic <script src>: not supported by the single-file build")
    page, styles = inline_stylesheets(page)
    page = embed_site_pages(page)

    app, worker = bundle([entries, [WORKER_ENTRY]])
    embed = EMBED_JS.read_text(encoding="utf-8").replace("\r\n", "\n")
    main_script = inline_script_text(f"{embed}\n{app}", "the app bundle")
    glue_script = inline_script_text(glue, rel(glue_path))
    worker_script = inline_script_text(worker, "the worker bundle")
    if check:
        check_scripts({"the app bundle": main_script, "the worker script (glue + worker bundle)": f"{glue}\n;\n{worker}",
                       rel(glue_path): glue})

    csp = "; ".join([
        "default-src 'none'",
        f"script-src {sha256_source(glue_script)} {sha256_source(main_script)} 'wasm-unsafe-eval'",
        "worker-src blob:",
        "style-src 'unsafe-inline'",
        "img-src data: blob:",
        "connect-src 'none'",
        "object-src 'none'",
        "base-uri 'none'",
        "form-action 'none'",
    ])
    head_extra = (f"<meta http-equiv=\"Content-Security-Policy\" content=\"{csp}\">\n"
                  f"  <style>\n{''.join(styles)}{stylesheet(EMBED_CSS)}</style>\n")
    m = re.search(r"<meta charset=\"utf-8\">\n", page, re.I)
    if not m:
        fail("www/index.html: no <meta charset=\"utf-8\"> to put the policy after")
    # The policy goes first in <head>, before anything it governs.
    page = page[: m.end()] + "  " + head_extra + page[m.end():]

    b64 = base64.b64encode(wasm).decode("ascii")
    b64 = "\n".join(b64[i:i + 120] for i in range(0, len(b64), 120))
    licences = "\n".join(p.read_text(encoding="utf-8").replace("\r\n", "\n") for p in WASM_LICENCES)
    if re.search(r"</script", licences, re.I):
        fail("a wasm data licence contains </script")
    body_end = (
        f"<script type=\"text/plain\" id=\"halfcar-wasm-licences\">\n{licences}</script>\n"
        f"<script type=\"text/plain\" id=\"halfcar-wasm\">\n{b64}\n</script>\n"
        f"<script id=\"halfcar-glue\">{glue_script}</script>\n"
        f"<script type=\"text/plain\" id=\"halfcar-worker\">{worker_script}</script>\n"
        f"<script>{main_script}</script>\n"
    )
    if page.count("</body>") != 1:
        fail("www/index.html must have exactly one </body>")
    page = page.replace("</body>", body_end + "</body>")
    page = page.replace("<html lang=\"en\">", "<html lang=\"en\">\n<!-- halfcar single-file calculator, generated by scripts/build_dist.py from www/ (do not edit) -->", 1)

    bad = external_refs(page)
    if bad:
        fail("the single file would reference other files:\n  " + "\n  ".join(bad))

    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(out.suffix + ".tmp")
    tmp.write_text(page, encoding="utf-8", newline="\n")
    tmp.replace(out)
    say(f"{rel(out)}: {out.stat().st_size} B (wasm {len(wasm)} B as base64, app bundle {len(app)} B, "
        f"worker bundle {len(worker)} B, glue {len(glue)} B; entries {', '.join(rel(e) for e in entries)})")


def main() -> None:
    ap = argparse.ArgumentParser(description="Assemble dist/halfcar.html, the single-file calculator.")
    ap.add_argument("--out", type=Path, default=DEFAULT_OUT, help="output file (default: %(default)s)")
    ap.add_argument("--no-check", action="store_true", help="skip the syntax check of the inlined scripts")
    args = ap.parse_args()
    build(args.out.resolve(), check=not args.no_check)


if __name__ == "__main__":
    main()
