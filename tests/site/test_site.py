"""The static site of ``make html`` in headless Chromium, offline: ``make site-test``.

The site in build/html/ is opened twice, from a server on 127.0.0.1 and from
disk (file://), in Debian's Chromium driven by Playwright, with every request
that is not to that server or that folder aborted and recorded. From the index,
every notebook page it links is visited. On each page: no request left the
machine, every image loaded, every internal link resolves (a file of the site,
or an anchor of the page), MathJax typeset every equation without an error and
no raw ``$...$`` is left in the rendered text, and the page raised no error.
Screenshots go to build/site/.
"""
from __future__ import annotations

import functools
import http.server
import sys
import importlib.util
import re
import threading
from pathlib import Path
from urllib.parse import unquote, urldefrag, urlparse

import pytest

ROOT = Path(__file__).resolve().parents[2]
SITE = ROOT / "build" / "html"
SHOTS = ROOT / "build" / "site"

# the Chromium of the explorer's browser test, with its flags for this closed network
_spec = importlib.util.spec_from_file_location("browser_conftest", ROOT / "tests" / "browser" / "conftest.py")
_browser = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_browser)

#: ms MathJax may take to typeset a page of a few dozen equations on two shared cores
TYPESET_TIMEOUT = 120_000
#: JavaScript: true once MathJax 2 has loaded and its queue is empty (or the page has no MathJax)
TYPESET_DONE = """() => !document.querySelector('script[src*="MathJax.js"]') ||
  (window.MathJax && MathJax.Hub && MathJax.isReady && MathJax.Hub.queue.pending === 0
   && MathJax.Hub.queue.running === 0)"""
#: JavaScript: what the checks need from a page
INSPECT = """() => {
  const rendered = [...document.querySelectorAll('.jp-RenderedMarkdown, .jp-RenderedHTMLCommon, body > p, td')];
  const text = rendered.map(el => {
    const copy = el.cloneNode(true);
    copy.querySelectorAll('pre, code, script, style').forEach(n => n.remove());
    return copy.innerText;
  }).join('\\n');
  return {
    images: [...document.images].map(img => ({src: img.currentSrc.slice(0, 80), ok: img.complete && img.naturalWidth > 0})),
    links: [...document.querySelectorAll('a[href]')].map(a => a.getAttribute('href')),
    ids: [...document.querySelectorAll('[id]')].map(el => el.id),
    text: text,
    mathSources: document.querySelectorAll('script[type^="math/tex"]').length,
    mathRendered: document.querySelectorAll('.MathJax, .MathJax_Display, .MathJax_SVG, .MathJax_SVG_Display').length,
    mathErrors: document.querySelectorAll('.MathJax_Error, merror, .mjx-merror').length,
    mathjax: window.MathJax ? window.MathJax.version || 'loaded' : null,
    fonts: [...document.fonts].filter(f => f.status === 'loaded').map(f => f.family),
  };
}"""
RAW_MATH = re.compile(r"\$[^$\n]+\$")


def _markdown_has_math(page: Path) -> bool:
    """Whether the notebook behind `page` has a $ in a Markdown cell or a Markdown output."""
    import nbformat

    nb = nbformat.read(ROOT / "notebooks" / f"{page.stem}.ipynb", as_version=4)
    texts = [c.source for c in nb.cells if c.cell_type == "markdown"]
    texts += [o.get("data", {}).get("text/markdown", "") for c in nb.cells for o in c.get("outputs", [])]
    return any(RAW_MATH.search(t) for t in texts)


@pytest.fixture(scope="module")
def site() -> Path:
    if not (SITE / "index.html").exists():
        sys.path.insert(0, str(ROOT / "tests" / "tools"))
        from render_site import build

        build(SITE)
    SHOTS.mkdir(parents=True, exist_ok=True)
    return SITE


@pytest.fixture(scope="module")
def server(site):
    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(Quiet, directory=str(site)))
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{httpd.server_address[1]}/"
    finally:
        httpd.shutdown()
        httpd.server_close()
        thread.join(timeout=10)


@pytest.fixture(scope="module")
def browser(site, tmp_path_factory):
    if not _browser.CHROMIUM.exists():
        pytest.fail(f"{_browser.CHROMIUM} is missing: install Debian's chromium (apt-get install chromium); "
                    ".ci/run does this before `make site-test`")
    from playwright.sync_api import sync_playwright

    scratch = SHOTS / "chromium"
    env = {"HOME": str(scratch / "home"), "TMPDIR": str(scratch / "tmp")}
    for path in env.values():
        Path(path).mkdir(parents=True, exist_ok=True)
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=str(_browser.CHROMIUM), args=_browser.CHROMIUM_ARGS,
                                     headless=True, env=env)
        try:
            yield browser
        finally:
            browser.close()


def _resolve(base_page: Path, href: str, site: Path) -> Path | None:
    """The file of the site an internal href points to (None for an external link)."""
    parsed = urlparse(href)
    if parsed.scheme in ("http", "https", "mailto") or parsed.netloc:
        return None
    path = unquote(urldefrag(parsed.path)[0]) if parsed.path else base_page.name
    return (base_page.parent / path).resolve()


@pytest.mark.parametrize("how", ["server", "disk"])
def test_site_works_offline(site, server, browser, how, request):
    base = server if how == "server" else site.as_uri() + "/"
    allowed = (server, site.as_uri() + "/", "data:")
    context = browser.new_context(viewport={"width": 1300, "height": 900})
    blocked, errors = [], []

    def route(r):
        if r.request.url.startswith(allowed):
            r.continue_()
        else:
            blocked.append(r.request.url)
            r.abort()

    context.route("**/*", route)
    page = context.new_page()
    page.set_default_timeout(60_000)
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    try:
        page.goto(base + "index.html")
        index = page.evaluate(INSPECT)
        page.screenshot(path=str(SHOTS / f"{how}-index.png"), full_page=True)
        pages = sorted({unquote(h) for h in index["links"] if h.endswith(".html") and "/" not in h})
        expected = sorted(p.name for p in site.glob("[0-9]*.html"))
        assert pages == expected, f"the index links {pages}, the site has {expected}"
        visited = {"index.html": index}
        for name in pages:
            page.goto(base + name)
            page.wait_for_function(TYPESET_DONE, timeout=TYPESET_TIMEOUT)
            visited[name] = page.evaluate(INSPECT)
            page.screenshot(path=str(SHOTS / f"{how}-{Path(name).stem}.png"))

        for name, seen in visited.items():
            where = site / name
            bad = [img["src"] for img in seen["images"] if not img["ok"]]
            assert not bad, f"{name}: images that did not load: {bad}"
            for href in seen["links"]:
                target = _resolve(where, href, site)
                if target is None:
                    continue
                assert target.is_relative_to(site) and target.is_file(), f"{name}: link {href!r} resolves to nothing"
                fragment = urldefrag(href)[1]
                if fragment and target == where.resolve():
                    # HTML looks the fragment up as written, then percent-decoded
                    assert {fragment, unquote(fragment)} & set(seen["ids"]), f"{name}: anchor {href!r} is not on the page"
            raw = RAW_MATH.findall(seen["text"])
            assert not raw, f"{name}: equations left as raw TeX: {raw[:5]}"
            if name != "index.html":
                assert seen["mathjax"] and seen["mathjax"].startswith("2."), f"{name}: MathJax did not load"
                assert seen["mathErrors"] == 0, f"{name}: {seen['mathErrors']} equations failed to typeset"
                if _markdown_has_math(where):
                    assert seen["mathSources"] > 0 and seen["mathRendered"] >= seen["mathSources"], \
                        f"{name}: {seen['mathSources']} equations found, {seen['mathRendered']} typeset"
                    # the bundled web font, not the fallback to whatever fonts the machine has
                    assert any("STIX" in family for family in seen["fonts"]), \
                        f"{name}: MathJax's web fonts did not load ({seen['fonts']})"
        if how == "server":  # the links of the index and the pages, fetched from the server
            for href in sorted({h for n in visited for h in visited[n]["links"]
                                if _resolve(site / n, h, site) is not None and not h.startswith("#")}):
                response = context.request.get(base + urldefrag(href)[0])
                assert response.ok, f"{href}: HTTP {response.status}"
        assert not blocked, f"the site asked for resources off this machine: {sorted(set(blocked))[:10]}"
        assert not errors, f"a page raised: {errors}"
    finally:
        context.close()
