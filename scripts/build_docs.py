#!/usr/bin/env python3
"""Render docs/validation.md and docs/validation-notes.md as static pages in www/
(validation.html, validation-notes.html), so the calculator's "validation
notes" link works when www/ is served as it is.

Uses Python-Markdown (installed by scripts/setup.sh); links between the two
notes are rewritten from .md to .html. Output pages carry a strict CSP and no
scripts.
"""
import html
import pathlib
import re
import sys

import markdown

ROOT = pathlib.Path(__file__).resolve().parent.parent
PAGES = [("docs/validation.md", "www/validation.html"), ("docs/validation-notes.md", "www/validation-notes.html")]
# The pages' stylesheet; its final line break is not part of the <style> element.
STYLE = (ROOT / "scripts/docs.css").read_text(encoding="utf-8").removesuffix("\n")


def render(src: pathlib.Path) -> str:
    text = src.read_text(encoding="utf-8")
    body = markdown.markdown(text, extensions=["tables", "fenced_code"], output_format="html")
    body = re.sub(r'href="([\w.-]+)\.md"', r'href="\1.html"', body)
    title = html.escape(text.splitlines()[0].lstrip("# ").strip() if text else src.name)
    return (
        "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
        "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src 'unsafe-inline'\">"
        f"<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>{title}</title>"
        f"<style>{STYLE}</style></head><body><p><a href=\"index.html\">← back to the calculator</a></p>{body}</body></html>\n"
    )


def main() -> int:
    for src, dst in PAGES:
        s, d = ROOT / src, ROOT / dst
        d.write_text(render(s), encoding="utf-8")
        print(f"build_docs: {dst} ({d.stat().st_size} B)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
