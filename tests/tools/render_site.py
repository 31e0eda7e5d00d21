"""The compendium as a static web site that works offline (``make html``).

``python tests/tools/render_site.py OUT`` renders the committed notebooks, as they are
(nothing is executed), into ``OUT``: ``index.html`` lists each notebook with
the question it answers and the figures it writes, taken from the README's
table of notebooks, and links to one page per notebook and to the figure
files, copied from ``figures/``. Every resource is local: MathJax comes from
the ``jupyter-server-mathjax`` package (MathJax 2.7, Apache-2.0) and is copied
into ``OUT/mathjax/``, the pages carry their CSS and images inline, and the
loaders of require.js, the widget manager and Mermaid, which the default
template fetches from content networks, are left out. A widget, which needs a kernel,
is replaced by a note that links the notebook's figures.
"""
from __future__ import annotations

import html
import re
import shutil
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
#: MathJax 2's configuration shipped by jupyter-server-mathjax (it has no CommonHTML output, and of the
#: web fonts only STIX, which the template selects)
MATHJAX_CONFIG = "TeX-AMS-MML_HTMLorMML-full,Safe"
_WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
#: the lab template without the loaders it fetches from content networks (require.js, the widget
#: manager, Mermaid, for which the notebooks have no use); the test of the site checks none is left
_TEMPLATE = """{%- extends 'index.html.j2' -%}
{%- block html_head_js_requirejs -%}{%- endblock html_head_js_requirejs -%}
{%- block jupyter_widgets -%}{%- endblock jupyter_widgets -%}
{%- block html_head_js_mermaidjs -%}{%- endblock html_head_js_mermaidjs -%}
{%- block html_head_js_mathjax -%}
<script type="text/x-mathjax-config">
MathJax.Hub.Config({"HTML-CSS": {availableFonts: [], preferredFont: null, webFont: "STIX-Web", imageFont: null}});
</script>
{{ super() }}
{%- endblock html_head_js_mathjax -%}
"""


@dataclass(frozen=True)
class Entry:
    """One row of the README's table of notebooks.

    Attributes
    ----------
    name : str
        Notebook stem, e.g. ``"02_figure2_displacement"``.
    question : str
        The question it answers (Markdown).
    figures : tuple of str
        Stems (or file names) of the figures it writes.
    """

    name: str
    question: str
    figures: tuple[str, ...]


def notebook_table(readme: str) -> list[Entry]:
    """The README's table of notebooks: the rows of the table whose header starts with ``| Notebook |``.

    Examples
    --------
    >>> text = "| Notebook | Question | Figures |\\n|---|---|---|\\n| `01_a` | Why? | `f1`, `f2.csv` |\\n"
    >>> notebook_table(text)
    [Entry(name='01_a', question='Why?', figures=('f1', 'f2.csv'))]
    """
    lines = readme.splitlines()
    try:
        start = next(i for i, line in enumerate(lines) if line.startswith("| Notebook |"))
    except StopIteration:
        raise ValueError("the README has no table of notebooks (a header row starting '| Notebook |')") from None
    entries = []
    for line in lines[start + 2:]:
        if not line.startswith("|"):
            break
        cells = [cell.strip() for cell in line.strip().strip("|").split("|")]
        if len(cells) != 3:
            raise ValueError(f"README table row must have 3 cells (notebook, question, figures), got {line!r}")
        entries.append(Entry(cells[0].strip("`"), cells[1], tuple(re.findall(r"`([^`]+)`", cells[2]))))
    return entries


def _figure_files(stem: str, figures: Path) -> list[Path]:
    if "." in stem:
        return [figures / stem] if (figures / stem).exists() else []
    return sorted(figures.glob(f"{stem}.*"), key=lambda p: ("png", "pdf", "csv").index(p.suffix[1:])
                  if p.suffix[1:] in ("png", "pdf", "csv") else 9)


def _figure_links(entry: Entry, figures: Path) -> list[tuple[str, list[str]]]:
    """(stem, [relative file paths]) for each figure of `entry`; a figure with no file is an error."""
    links = []
    for stem in entry.figures:
        files = _figure_files(stem, figures)
        if not files:
            raise ValueError(f"README lists figure {stem!r} for {entry.name}, but figures/ has no file of it")
        links.append((stem, [f"figures/{p.name}" for p in files]))
    return links


def _markdown(text: str) -> str:
    from nbconvert.filters.markdown_mistune import markdown2html_mistune

    out = markdown2html_mistune(text).strip()
    return out[3:-4] if out.startswith("<p>") and out.endswith("</p>") and out.count("<p>") == 1 else out


def _nav_cell(entry: Entry, links):
    import nbformat

    figures = " · ".join(f"{stem} ({', '.join(f'[{Path(f).suffix[1:]}]({f})' for f in files)})"
                         for stem, files in links)
    return nbformat.v4.new_markdown_cell(f"[← All notebooks](index.html) · Figures: {figures}")


def _without_widgets(nb, entry: Entry, links) -> None:
    """Replace each widget view (it needs a kernel) by a note linking the notebook's PNG figures."""
    nb.metadata.pop("widgets", None)
    pngs = [f for _, files in links for f in files if f.endswith(".png")]
    shown = "".join(f"\n\n![{Path(f).stem}]({f})" for f in pngs)
    note = ("*An interactive widget: it runs in JupyterLab (`make lab`) or on Binder. "
            f"The figure this notebook writes:*{shown}")
    for cell in nb.cells:
        for output in cell.get("outputs", []):
            if _WIDGET_VIEW in output.get("data", {}):
                output["data"] = {"text/markdown": note}


def _exporter(mathjax: str):
    from jinja2 import DictLoader
    from nbconvert import HTMLExporter

    return HTMLExporter(template_name="lab", extra_loaders=[DictLoader({"site.html.j2": _TEMPLATE})],
                        template_file="site.html.j2", mathjax_url=f"{mathjax}?config={MATHJAX_CONFIG}",
                        embed_images=True)


def _index(entries, links, title: str, intro: str) -> str:
    rows = []
    for entry in entries:
        figures = "<br>".join(
            f"{html.escape(stem)}: " + ", ".join(f'<a href="{f}">{Path(f).suffix[1:]}</a>' for f in files)
            for stem, files in links[entry.name])
        rows.append(f'<tr><td><a href="{entry.name}.html"><code>{html.escape(entry.name)}</code></a></td>'
                    f"<td>{_markdown(entry.question)}</td><td>{figures}</td></tr>")
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>{html.escape(title)}</title>
<style>
body {{ font-family: serif; max-width: 70em; margin: 2em auto; padding: 0 1em; line-height: 1.45; }}
table {{ border-collapse: collapse; }} td, th {{ border: 1px solid #ccc; padding: 0.4em 0.6em; vertical-align: top; }}
th {{ background: #f3f3f3; text-align: left; }} code {{ font-size: 0.95em; }}
</style></head>
<body>
<h1>{html.escape(title)}</h1>
<p>{intro}</p>
<table>
<thead><tr><th>Notebook</th><th>Question it answers</th><th>Figures it writes</th></tr></thead>
<tbody>
{chr(10).join(rows)}
</tbody></table>
</body></html>
"""


def build(out, root=ROOT) -> list[Path]:
    """Render the committed notebooks of `root` and an index into `out`; return the pages written.

    Parameters
    ----------
    out : str or Path
        Output folder; emptied first.
    root : str or Path
        The compendium (README.md, notebooks/, figures/).

    Returns
    -------
    list of Path
        ``index.html`` first, then one page per notebook, in the README's order.
    """
    import nbformat
    import jupyter_server_mathjax

    root, out = Path(root), Path(out)
    readme = (root / "README.md").read_text()
    entries = notebook_table(readme)
    notebooks = {p.stem for p in (root / "notebooks").glob("[0-9]*.ipynb")}
    listed = {e.name for e in entries}
    if listed != notebooks:
        raise ValueError(f"the README's table lists {sorted(listed)}, notebooks/ has {sorted(notebooks)}")
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    shutil.copytree(Path(jupyter_server_mathjax.__file__).parent / "static", out / "mathjax")
    shutil.copytree(root / "figures", out / "figures")

    exporter = _exporter("mathjax/MathJax.js")
    links = {e.name: _figure_links(e, out / "figures") for e in entries}
    pages = []
    for entry in entries:
        nb = nbformat.read(root / "notebooks" / f"{entry.name}.ipynb", as_version=4)
        _without_widgets(nb, entry, links[entry.name])
        nb.cells.insert(0, _nav_cell(entry, links[entry.name]))
        body, _ = exporter.from_notebook_node(nb, resources={"metadata": {"name": entry.name}})
        pages.append(out / f"{entry.name}.html")
        pages[-1].write_text(body, encoding="utf-8")

    title = re.search(r"^# (.+)$", readme, re.M).group(1)
    intro = _markdown(readme.split("\n\n")[1])
    (out / "index.html").write_text(_index(entries, links, title, intro), encoding="utf-8")
    return [out / "index.html", *pages]


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print("usage: python tests/tools/render_site.py OUT", file=sys.stderr)
        return 2
    for page in build(argv[0]):
        print("wrote", page)
    return 0


if __name__ == "__main__":
    sys.exit(main())
