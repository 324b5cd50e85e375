"""Checks of the built site (run by scripts/docs after sphinx-build).

1. Links: every internal link (href, src) of every HTML page resolves to a file of the
   site, and its #fragment to an id on the target page; external links are only
   counted (the site is built offline).
2. Browser (with --browser CHROMIUM): headless Chromium opens the given pages, and the
   check fails on an error page, an image that did not load, or math left unrendered
   (TeX delimiters in the text, or a page with math but no MathJax output). The DOM
   attributes read here are set by _static/page-check.js. A screenshot of each page
   is written to --screenshots DIR.

    python docs/tools/check_site.py target/site [--browser chromium --screenshots DIR PAGE...]
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit


class _Page(HTMLParser):
    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.links: list[str] = []
        self.ids: set[str] = set()

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if "id" in attrs and attrs["id"]:
            self.ids.add(attrs["id"])
        if tag == "a" and attrs.get("name"):
            self.ids.add(attrs["name"])
        for key in ("href", "src"):
            value = attrs.get(key)
            if value and not (tag == "link" and attrs.get("rel") in ("preconnect", "dns-prefetch")):
                self.links.append(value)


def _parse(path: Path) -> _Page:
    page = _Page()
    page.feed(path.read_text(encoding="utf-8", errors="replace"))
    return page


def check_links(site: Path) -> list[str]:
    site = site.resolve()
    pages = {p: _parse(p) for p in site.rglob("*.html") if "_static" not in p.parts and "rust" not in p.relative_to(site).parts[:1]}
    problems: list[str] = []
    external = 0
    ids_cache: dict[Path, set[str]] = {p: pg.ids for p, pg in pages.items()}
    for path, page in pages.items():
        for link in page.links:
            parts = urlsplit(link)
            if parts.scheme in ("http", "https", "mailto", "data", "javascript"):
                external += 1
                continue
            if parts.scheme or parts.netloc:
                problems.append(f"{path.relative_to(site)}: unexpected link {link}")
                continue
            target = path if not parts.path else (path.parent / unquote(parts.path)).resolve()
            if site not in target.parents and target != site:
                problems.append(f"{path.relative_to(site)}: link out of the site {link}")
                continue
            if target.is_dir():
                target = target / "index.html"
            if not target.exists():
                problems.append(f"{path.relative_to(site)}: broken link {link}")
                continue
            if parts.fragment and target.suffix == ".html" and "rust" not in target.relative_to(site).parts[:1]:
                ids = ids_cache.get(target)
                if ids is None:
                    ids = ids_cache[target] = _parse(target).ids
                if unquote(parts.fragment) not in ids:
                    problems.append(f"{path.relative_to(site)}: no #{parts.fragment} in {link}")
    print(f"links: {len(pages)} pages, {sum(len(p.links) for p in pages.values())} links "
          f"({external} external, not followed), {len(problems)} broken")
    return problems


_TEXT_BLOCKS = re.compile(r"<(script|style|pre|code|textarea)\b.*?</\1>", re.S | re.I)
_TAGS = re.compile(r"<[^>]+>")
_TEX = re.compile(r"\\\(|\\\)|\\\[|\\\]|\$\$|\\frac|\\left|\\sqrt")


def check_in_browser(site: Path, chromium: str, shots: Path, pages: list[str]) -> list[str]:
    shots.mkdir(parents=True, exist_ok=True)
    problems: list[str] = []
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
             "--virtual-time-budget=20000", "--window-size=1280,1800"]
    for name in pages:
        url = (site / name).resolve().as_uri()
        dom = subprocess.run([chromium, *flags, "--dump-dom", url], capture_output=True,
                             text=True, timeout=180).stdout
        shot = shots / (name.replace("/", "-").removesuffix(".html") + ".png")
        subprocess.run([chromium, *flags, f"--screenshot={shot}", url], capture_output=True,
                       timeout=180)
        root = re.search(r"<html[^>]*>", dom)
        attrs = dict(re.findall(r'data-([a-z-]+)="([^"]*)"', root.group(0))) if root else {}
        text = _TAGS.sub(" ", _TEXT_BLOCKS.sub(" ", dom))
        has_math = 'class="math' in (site / name).read_text(encoding="utf-8")
        found = []
        if not dom.strip() or "ERR_FILE_NOT_FOUND" in dom or "<title>" not in dom:
            found.append("error page or empty DOM")
        if "broken-images" not in attrs:
            found.append("page-check.js did not run")
        elif attrs["broken-images"] != "0":
            found.append(f"{attrs['broken-images']} of {attrs.get('images')} images did not load")
        if name.startswith("tutorials/") and attrs.get("images", "0") == "0":
            found.append("a tutorial without a figure (its plots were not rendered)")
        if attrs.get("math-error"):
            found.append("MathJax failed")
        if has_math and attrs.get("math-rendered", "0") == "0":
            found.append("math on the page but no MathJax output")
        tex = _TEX.findall(text)
        if tex:
            found.append(f"unrendered TeX in the text: {sorted(set(tex))}")
        if not shot.exists() or shot.stat().st_size == 0:
            found.append("no screenshot")
        print(f"browser: {name}: images {attrs.get('images', '?')} (broken {attrs.get('broken-images', '?')}), "
              f"formulas {attrs.get('math-rendered', '?')}, screenshot {shot}"
              + ("" if not found else " -- " + "; ".join(found)))
        problems += [f"{name}: {f}" for f in found]
    return problems


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("site", type=Path)
    parser.add_argument("--browser", help="Chromium executable for the browser check")
    parser.add_argument("--screenshots", type=Path, default=Path("target/site-check"))
    parser.add_argument("pages", nargs="*", default=["index.html"])
    args = parser.parse_intermixed_args()
    problems = check_links(args.site)
    if args.browser:
        problems += check_in_browser(args.site, args.browser, args.screenshots, args.pages)
    for p in problems:
        print("  " + p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
