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

How the bundling works, and why this way: a small dependency-ordered bundler
below, in the standard library, instead of esbuild or rollup. The app's
modules are plain ES modules with static `import ... from './x.js'` lines and
`export` declarations at the start of a line, no cycles, no dynamic import,
no top-level await. Each module becomes a function scope that returns its
exports; its imports become `const` bindings of the modules before it (in
dependency order, each module evaluated once); `../pkg/halfcar.js` maps to
the no-modules glue's `wasm_bindgen` (which is both the init function and the
namespace of the exports); `import.meta.url` (only in app.js's served-page
path, which HALFCAR_EMBED bypasses) becomes `location.href`. Anything else of
module syntax is an error here, not a silent mis-bundle, and `node --check`
parses the result as a classic script. This keeps the tool chain without npm
build dependencies (nothing to pin, audit or download beyond the tests'
playwright-core) and the output readable: the bundle is the sources, in order.

Standard library only (Python >= 3.11 for tomllib).
"""

from __future__ import annotations

import argparse
import base64
import hashlib
import html
import posixpath
import re
import shutil
import subprocess
import sys
import tempfile
import tomllib
from html.parser import HTMLParser
from pathlib import Path
from typing import NoReturn

ROOT = Path(__file__).resolve().parent.parent
WWW = ROOT / "www"
CONFIG = ROOT / "wasm-pack.toml"
EMBED_JS = ROOT / "scripts" / "dist-embed.js"
EMBED_CSS = ROOT / "scripts" / "dist-embed.css"  # the embedded pages' <details> (embed_site_pages)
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

IDENT = r"[A-Za-z_$][\w$]*"
# `import <clause> from '<spec>';` (the clause may span lines: `{ a,\n b }`)
IMPORT_FROM_RE = re.compile(r"^import\s+(?P<clause>[\w$*{}\s,]+?)\s+from\s*(?P<q>['\"])(?P<spec>[^'\"\n]+)(?P=q)[ \t]*;?", re.M)
IMPORT_BARE_RE = re.compile(r"^import\s*(?P<q>['\"])(?P<spec>[^'\"\n]+)(?P=q)[ \t]*;?", re.M)
EXPORT_DECL_RE = re.compile(rf"^export\s+(?P<default>default\s+)?(?P<kind>(?:async\s+)?function\s*\*?|class|const)\s+(?P<name>{IDENT})", re.M)
EXPORT_LIST_RE = re.compile(r"^export\s*\{(?P<list>[^}]*)\}[ \t]*;?", re.M)
ANY_EXPORT_RE = re.compile(r"^export\b.*", re.M)


# Words after which a `/` starts a regular expression, not a division.
REGEX_AFTER_WORDS = {"return", "typeof", "instanceof", "in", "of", "new", "delete", "void", "throw",
                     "case", "do", "else", "yield", "await", "export", "default"}


def code_line_starts(src: str, where: str) -> set[int]:
    """Offsets of the lines that start in code, not inside a comment, string,
    template literal or regular expression: only there can an `import` or
    `export` statement begin. A small lexer; `/` after `)` is taken as a
    division (the usual heuristic), and `node --check` of the result catches
    what a mistake here would break."""
    starts = {0}
    n = len(src)
    i = 0
    depth = 0
    templates: list[int] = []  # brace depth at each open `${`
    last = ""  # "id", "kw", "num", "str" or the last punctuator

    def skip_template(i: int) -> int:
        """From inside a template's text to its end (after '`') or into a `${` (after it)."""
        nonlocal depth
        while i < n:
            ch = src[i]
            if ch == "\\":
                i += 2
            elif ch == "`":
                return i + 1
            elif src.startswith("${", i):
                templates.append(depth)
                depth += 1
                return i + 2
            else:
                i += 1
        fail(f"{where}: unterminated template literal")

    while i < n:
        c = src[i]
        if c == "\n":
            starts.add(i + 1)
            i += 1
        elif c in " \t\r\f\v\ufeff":
            i += 1
        elif src.startswith("//", i):
            j = src.find("\n", i)
            i = n if j < 0 else j
        elif src.startswith("/*", i):
            j = src.find("*/", i + 2)
            if j < 0:
                fail(f"{where}: unterminated comment")
            i = j + 2
        elif c in "'\"":
            j = i + 1
            while j < n and src[j] != c:
                if src[j] == "\n":
                    fail(f"{where}: unterminated string at offset {i}")
                j += 2 if src[j] == "\\" else 1
            i = j + 1
            last = "str"
        elif c == "`":
            i = skip_template(i + 1)
            last = "str"
        elif c == "/":
            if last in ("id", "num", "str") or last in (")", "]"):
                i += 1
                last = "/"
                continue
            j = i + 1
            in_class = False
            while j < n and src[j] != "\n":
                ch = src[j]
                if ch == "\\":
                    j += 2
                    continue
                if ch == "[":
                    in_class = True
                elif ch == "]":
                    in_class = False
                elif ch == "/" and not in_class:
                    break
                j += 1
            if j >= n or src[j] != "/":
                fail(f"{where}: cannot read the regular expression at offset {i}")
            j += 1
            while j < n and (src[j].isalnum() or src[j] in "_$"):
                j += 1
            i = j
            last = "str"
        elif c.isalpha() or c in "_$" or ord(c) > 127:
            m = re.compile(r"[\w$]+").match(src, i)
            word = m[0]
            i = m.end()
            last = "kw" if word in REGEX_AFTER_WORDS else "id"
        elif c.isdigit() or (c == "." and i + 1 < n and src[i + 1].isdigit()):
            m = re.compile(r"[\w.]+(?:[eE][+-]\d+)?").match(src, i)
            i = m.end()
            last = "num"
        else:
            if c == "{":
                depth += 1
            elif c == "}":
                depth -= 1
                if templates and depth == templates[-1]:
                    templates.pop()
                    i = skip_template(i + 1)
                    last = "str"
                    continue
            i += 1
            last = c
    if depth != 0 or templates:
        fail(f"{where}: the bundler's lexer lost track of the braces (depth {depth} at the end)")
    return starts


def sub_in_code(pattern: re.Pattern, repl, src: str, where: str) -> str:
    """pattern.sub(repl, src), only for matches that start a line of code."""
    starts = code_line_starts(src, where)
    return pattern.sub(lambda m: repl(m) if m.start() in starts else m[0], src)


def search_in_code(pattern: re.Pattern, src: str, where: str) -> re.Match | None:
    starts = code_line_starts(src, where)
    return next((m for m in pattern.finditer(src) if m.start() in starts), None)


class Bundler:
    """Bundles ES modules into one classic script (see the module docstring)."""

    def __init__(self, externals: dict[Path, str]):
        self.externals = {p.resolve(): expr for p, expr in externals.items()}
        self.var: dict[Path, str] = {}
        self.order: list[tuple[Path, str]] = []  # (path, wrapped code), dependencies first
        self.visiting: list[Path] = []
        self.licences: list[Path] = []  # LICENSE files of the vendored libraries bundled

    def bundle(self, entries: list[Path]) -> str:
        for e in entries:
            self._add(e.resolve(), entry=True)
        names = ", ".join(rel(e) for e in entries)
        parts = [f"// Bundle of {names} (generated by scripts/build_dist.py from the www/ sources; do not edit).\n"]
        for lic in self.licences:
            text = lic.read_text(encoding="utf-8").strip()
            if "*/" in text:
                fail(f"{rel(lic)} contains '*/'")
            parts.append(f"/* {rel(lic)} (bundled below):\n\n{text}\n*/\n")
        parts.append("(function () {\n'use strict';\n")
        parts += [code for _, code in self.order]
        parts.append("})();\n")
        return "".join(parts)

    def _add(self, path: Path, entry: bool = False) -> str:
        if path in self.externals:
            return self.externals[path]
        if path in self.visiting:
            cycle = " -> ".join(rel(p) for p in self.visiting[self.visiting.index(path):] + [path])
            fail(f"import cycle (not supported by the bundler): {cycle}")
        if path in self.var:
            return self.var[path]
        if not path.is_file():
            fail(f"{rel(path)}: no such module")
        self.visiting.append(path)
        src = path.read_text(encoding="utf-8").replace("\r\n", "\n")
        lic = path.parent / "LICENSE"
        if (WWW / "vendor") in path.parents and lic.is_file() and lic not in self.licences:
            self.licences.append(lic)
        where = rel(path)

        def resolve(spec: str) -> Path:
            if not spec.startswith(("./", "../")):
                fail(f"{where}: import of '{spec}': only relative imports can be bundled")
            return Path(posixpath.normpath(posixpath.join(path.parent.as_posix(), spec))).resolve()

        def import_from(m: re.Match) -> str:
            dep = resolve(m["spec"])
            ns = self._add(dep)
            default = ns if dep in self.externals else f"{ns}.default"
            return "; ".join(import_bindings(m["clause"], ns, default, where)) + ";"

        def import_bare(m: re.Match) -> str:
            self._add(resolve(m["spec"]))
            return f"/* import '{m['spec']}' */"

        code = sub_in_code(IMPORT_FROM_RE, import_from, src, where)
        code = sub_in_code(IMPORT_BARE_RE, import_bare, code, where)
        leftover = search_in_code(re.compile(r"^import\s*[\w$*{'\"]", re.M), code, where)
        if leftover:
            fail(f"{where}: cannot bundle this import: {code[leftover.start():].splitlines()[0]!r}")

        exports: dict[str, str] = {}

        def export_decl(m: re.Match) -> str:
            if m["default"]:
                if m["kind"] == "const":
                    fail(f"{where}: 'export default const' is not JavaScript")
                exports["default"] = m["name"]
            else:
                exports[m["name"]] = m["name"]
            return f"{m['kind']} {m['name']}"

        def export_list(m: re.Match) -> str:
            for part in m["list"].split(","):
                part = part.strip()
                if not part:
                    continue
                pm = re.fullmatch(rf"({IDENT})(?:\s+as\s+({IDENT}))?", part)
                if not pm:
                    fail(f"{where}: cannot bundle the export {part!r}")
                exports[pm[2] or pm[1]] = pm[1]
            return ""

        code = sub_in_code(EXPORT_DECL_RE, export_decl, code, where)
        code = sub_in_code(EXPORT_LIST_RE, export_list, code, where)
        leftover = search_in_code(ANY_EXPORT_RE, code, where)
        if leftover:
            fail(f"{where}: cannot bundle this export (supported: export function/class/const NAME, "
                 f"export default function/class NAME, export {{ a as b }}): {leftover[0]!r}")
        code = code.replace("import.meta.url", "location.href")

        self.visiting.pop()
        if entry:
            wrapped = f"// ---- {where} (entry)\n(function () {{\n{code.rstrip()}\n}})();\n"
            self.var[path] = "undefined"
        else:
            var = f"__halfcar_m{len(self.var) + 1}"
            self.var[path] = var
            members = ", ".join(f"{k}: {v}" if k.isidentifier() else f"'{k}': {v}" for k, v in exports.items())
            wrapped = (f"// ---- {where}\nconst {var} = (function () {{\n{code.rstrip()}\n"
                       f"return Object.freeze({{ __proto__: null{', ' if members else ''}{members} }});\n}})();\n")
        self.order.append((path, wrapped))
        return self.var[path]


def import_bindings(clause: str, ns: str, default: str, where: str) -> list[str]:
    """`X, * as Y` / `{ a, b as c }` / ... -> const declarations."""
    c = " ".join(clause.split())
    out = []
    m = re.match(rf"^({IDENT})\s*(?:,\s*(.*))?$", c)
    if m and not c.startswith(("{", "*")):
        out.append(f"const {m[1]} = {default}")
        c = (m[2] or "").strip()
    if c.startswith("*"):
        m = re.fullmatch(rf"\*\s*as\s+({IDENT})", c)
        if not m:
            fail(f"{where}: cannot bundle the import clause {clause!r}")
        out.append(f"const {m[1]} = {ns}")
    elif c.startswith("{"):
        m = re.fullmatch(r"\{(.*)\}", c)
        if not m:
            fail(f"{where}: cannot bundle the import clause {clause!r}")
        names = []
        for part in m[1].split(","):
            part = part.strip()
            if not part:
                continue
            pm = re.fullmatch(rf"({IDENT})(?:\s+as\s+({IDENT}))?", part)
            if not pm:
                fail(f"{where}: cannot bundle the import {part!r}")
            names.append(f"{pm[1]}: {pm[2]}" if pm[2] else pm[1])
        out.append(f"const {{ {', '.join(names)} }} = {ns}")
    elif c:
        fail(f"{where}: cannot bundle the import clause {clause!r}")
    return out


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


def node_check(code: str, what: str) -> None:
    """Parse `code` as a classic script with Node.js (when it is on PATH)."""
    node = shutil.which("node")
    if not node:
        say(f"node is not on PATH: {what} not syntax-checked")
        return
    with tempfile.TemporaryDirectory() as d:
        f = Path(d) / "bundle.cjs"
        f.write_text(code, encoding="utf-8")
        r = subprocess.run([node, "--check", str(f)], capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"{what} is not a valid classic script:\n{r.stderr.strip()}")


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

    externals = {GLUE_IMPORT: GLUE_GLOBAL}
    app = Bundler(externals).bundle(entries)
    worker = Bundler(externals).bundle([WORKER_ENTRY])
    embed = EMBED_JS.read_text(encoding="utf-8").replace("\r\n", "\n")
    main_script = inline_script_text(f"{embed}\n{app}", "the app bundle")
    glue_script = inline_script_text(glue, rel(glue_path))
    worker_script = inline_script_text(worker, "the worker bundle")
    if check:
        node_check(main_script, "the app bundle")
        node_check(f"{glue}\n;\n{worker}", "the worker script")
        node_check(glue, rel(glue_path))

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
    body_end = (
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
    ap.add_argument("--no-check", action="store_true", help="skip the `node --check` of the bundles")
    args = ap.parse_args()
    build(args.out.resolve(), check=not args.no_check)


if __name__ == "__main__":
    main()
