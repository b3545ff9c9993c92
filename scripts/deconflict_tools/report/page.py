"""The study report as one self-contained HTML page (report --html).

The page is the Markdown report turned into HTML (the subset the report
writes: headings, paragraphs, pipe tables, images, *emphasis*, `code`,
links); each figure that has its curves recorded is drawn with dygraphs
(Debian's libjs-dygraphs, inlined) instead of its PNG: values on hover, a
configuration toggled on or off in every plot at once, linear or log axes,
zoom by dragging. The other figures are embedded as PNG data. Nothing is
fetched when the page is opened.

A figure's curves, as report/figures.py records them:
    {"title": ..., "xlabel": ..., "ylabel": ..., "xlog": bool, "ylog": bool,
     "step": bool, "panels": [{"title": "5 UAVs", "series": [
        {"label": config, "x": [...], "y": [...], "lo": [...] or None, "hi": [...] or None}]}]}
"""
import base64
import html
import json
import math
import os
import re

DYGRAPHS = "/usr/share/javascript/dygraphs"

LICENCE = ("dygraphs 2.2.1 (Debian package libjs-dygraphs), copyright 2006-2017 Dan Vanderkam and contributors, "
           "MIT licence: https://opensource.org/licenses/MIT (the full text is in /usr/share/doc/libjs-dygraphs/copyright)")

STYLE = """
body { font: 14px/1.45 system-ui, sans-serif; color: #222; max-width: 1200px; margin: 0 auto; padding: 0 16px 40px; }
table { border-collapse: collapse; margin: 8px 0; font-size: 13px; }
td, th { border-bottom: 1px solid #ddd; padding: 2px 8px; text-align: right; }
td:first-child, th:first-child { text-align: left; }
th { background: #f4f4f4; }
img { max-width: 100%; }
code { background: #f4f4f4; padding: 0 3px; }
.figure { border: 1px solid #ddd; padding: 8px; margin: 12px 0; }
.panels { display: flex; flex-wrap: wrap; gap: 12px; }
.panel { flex: 1 1 520px; min-width: 0; }
.panel h4 { margin: 4px 0; font-size: 13px; }
.plot { height: 280px; }
.controls label { margin-right: 12px; font-size: 13px; }
#configs { position: sticky; top: 0; background: #fff; border-bottom: 1px solid #ddd; padding: 6px 0; z-index: 5;
  font-size: 13px; }
#configs label { margin-right: 10px; white-space: nowrap; }
"""

SCRIPT = r"""
(function () {
  "use strict";
  const figures = JSON.parse(document.getElementById("figures").textContent);
  const colours = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
                   "#bcbd22", "#17becf", "#393b79", "#637939"];
  const configs = [];
  Object.values(figures).forEach(function (f) {
    f.panels.forEach(function (p) { p.series.forEach(function (s) { if (configs.indexOf(s.label) < 0) configs.push(s.label); }); });
  });
  const colourOf = function (label) { return colours[configs.indexOf(label) % colours.length]; };
  const graphs = [];
  // Rows [x, y1, y2, ...] (or [x, [lo, y, hi], ...] with bands) on the union of the series' x.
  function rows(series, bands) {
    const at = new Map();
    series.forEach(function (s, k) {
      s.x.forEach(function (x, j) {
        if (!at.has(x)) at.set(x, new Array(series.length).fill(null));
        const y = s.y[j];
        at.get(x)[k] = bands ? (y === null ? null : [s.lo[j] === null ? y : s.lo[j], y, s.hi[j] === null ? y : s.hi[j]]) : y;
      });
    });
    return Array.from(at.keys()).sort(function (a, b) { return a - b; }).map(function (x) { return [x].concat(at.get(x)); });
  }
  document.querySelectorAll("div.figure[data-figure]").forEach(function (box) {
    const f = figures[box.dataset.figure];
    const controls = box.querySelector(".controls");
    const logx = controls.querySelector(".logx"), logy = controls.querySelector(".logy");
    logx.checked = f.xlog; logy.checked = f.ylog;
    const mine = [];
    f.panels.forEach(function (p, k) {
      const element = box.querySelectorAll(".plot")[k];
      const bands = p.series.some(function (s) { return s.lo; });
      const g = new Dygraph(element, rows(p.series, bands), {
        labels: ["x"].concat(p.series.map(function (s) { return s.label; })),
        colors: p.series.map(function (s) { return colourOf(s.label); }),
        customBars: bands, stepPlot: f.step, connectSeparatedPoints: true, legend: "follow",
        labelsSeparateLines: true, xlabel: f.xlabel, ylabel: f.ylabel, strokeWidth: 1.5,
        highlightSeriesOpts: { strokeWidth: 2.5 }, logscale: f.ylog, axes: { x: { logscale: f.xlog } },
        axisLabelFontSize: 11,
      });
      g.seriesLabels = p.series.map(function (s) { return s.label; });
      mine.push(g);
      graphs.push(g);
    });
    logx.addEventListener("change", function () {
      mine.forEach(function (g) { g.updateOptions({ axes: { x: { logscale: logx.checked } } }); });
    });
    logy.addEventListener("change", function () {
      mine.forEach(function (g) { g.updateOptions({ logscale: logy.checked }); });
    });
  });
  // One switch per configuration, for every plot at once.
  const bar = document.getElementById("configs");
  configs.forEach(function (label) {
    const l = document.createElement("label");
    const box = document.createElement("input");
    box.type = "checkbox";
    box.checked = true;
    box.addEventListener("change", function () {
      graphs.forEach(function (g) {
        const k = g.seriesLabels.indexOf(label);
        if (k >= 0) g.setVisibility(k, box.checked);
      });
    });
    l.appendChild(box);
    const swatch = document.createElement("span");
    swatch.textContent = " ■ ";
    swatch.style.color = colourOf(label);
    l.appendChild(swatch);
    l.appendChild(document.createTextNode(label));
    bar.appendChild(l);
  });
  window.reportGraphs = graphs;
  window.reportReady = graphs.length;
})();
"""


def libraries():
    """(dygraph.min.js, dygraph.min.css) text; OSError when not installed."""
    with open(os.path.join(DYGRAPHS, "dygraph.min.js")) as f:
        js = f.read()
    with open(os.path.join(DYGRAPHS, "dygraph.min.css")) as f:
        css = f.read()
    return js, css


def inline(text):
    """Markdown inline markup of the report, on escaped text."""
    out = html.escape(text, quote=False)
    out = re.sub(r"`([^`]+)`", r"<code>\1</code>", out)
    out = re.sub(r"\*\*([^*]+)\*\*", r"<b>\1</b>", out)
    out = re.sub(r"(?<![\w*])\*([^*\n]+)\*(?![\w*])", r"<i>\1</i>", out)
    out = re.sub(r"\[([^\]]+)\]\(([^)\s]+)\)", r'<a href="\2">\1</a>', out)
    return out


def table_html(lines):
    cells = [[c.strip() for c in line.strip().strip("|").split("|")] for line in lines]
    body = [row for k, row in enumerate(cells) if k != 1 or not all(re.fullmatch(r":?-+:?", c) for c in row)]
    head, rest = body[0], body[1:]
    return ("<table><tr>" + "".join(f"<th>{inline(c)}</th>" for c in head) + "</tr>"
            + "".join("<tr>" + "".join(f"<td>{inline(c)}</td>" for c in row) + "</tr>" for row in rest) + "</table>")


def figure_html(name, caption, figure):
    panels = "".join(f'<div class="panel"><h4>{html.escape(p["title"])}</h4><div class="plot"></div></div>'
                     for p in figure["panels"])
    return (f'<div class="figure" data-figure="{html.escape(name)}"><b>{html.escape(figure["title"])}</b>'
            f'<div class="controls"><label><input type="checkbox" class="logx"> log x</label>'
            f'<label><input type="checkbox" class="logy"> log y</label>'
            f'<span class="note">hover for values, drag to zoom, double-click to zoom out</span></div>'
            f'<div class="panels">{panels}</div><p><i>{inline(caption)}</i></p></div>')


IMAGE = re.compile(r"!\[([^\]]*)\]\(([^)]+)\)")


def body_html(markdown, images, figures):
    """HTML of the report's Markdown; ![caption](name) becomes the
    interactive figure `name` when recorded, else the PNG images[name]."""
    out, block = [], []
    skip_caption = set()

    def flush():
        if not block:
            return
        if all(line.lstrip().startswith("|") for line in block):
            out.append(table_html(block))
        else:
            text = " ".join(block)
            if text.strip() not in skip_caption:
                out.append(f"<p>{inline(text)}</p>")
        block.clear()

    for line in markdown.splitlines():
        heading = re.match(r"(#{1,6}) (.*)", line)
        image = IMAGE.fullmatch(line.strip())
        if not line.strip():
            flush()
        elif heading:
            flush()
            level = len(heading.group(1))
            out.append(f"<h{level}>{inline(heading.group(2))}</h{level}>")
        elif image:
            flush()
            caption, name = image.groups()
            if name in figures:
                out.append(figure_html(name, caption, figures[name]))
                skip_caption.add(f"*{caption}.*")  # the caption line below the image is in the figure
            elif name in images:
                data = base64.b64encode(images[name]).decode()
                out.append(f'<p><img alt="{html.escape(caption)}" src="data:image/png;base64,{data}"></p>')
            else:
                out.append(f"<p>[{html.escape(caption)}: {html.escape(name)}]</p>")
        else:
            block.append(line)
    flush()
    return "\n".join(out)


def finite_or_none(values):
    return [v if v is not None and math.isfinite(v) else None for v in values]


def page(title, markdown, images, figures):
    """The whole page; OSError when dygraphs is not installed."""
    js, css = libraries()
    data = json.dumps(figures, allow_nan=False).replace("</", "<\\/")
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{html.escape(title)}</title>\n<!-- {LICENCE} -->\n"
            f"<style>{css}</style><style>{STYLE}</style></head><body>\n"
            "<div id=\"configs\"><b>configurations shown:</b> </div>\n"
            f"{body_html(markdown, images, figures)}\n"
            f"<script>{js}</script>\n<script type=\"application/json\" id=\"figures\">{data}</script>\n"
            f"<script>{SCRIPT}</script>\n</body></html>\n")
