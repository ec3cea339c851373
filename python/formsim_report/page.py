"""report.html: one self-contained page (figures inlined as SVG data URIs, no network), with a
self-check that the browser test reads back from the DOM."""
import html
import os

# Loads nothing: the policy blocks every fetch but inline style, inline script and data: images,
# so a reference to anything outside the page fails loudly (a console error) instead of quietly.
CSP = ("default-src 'none'; img-src data:; style-src 'unsafe-inline'; "
       "script-src 'unsafe-inline'")

CSS = """
body { font: 14px/1.45 system-ui, sans-serif; margin: 0 auto; max-width: 1180px;
       padding: 1em 2em 3em; color: #222; }
h1 { font-size: 1.5em; margin-bottom: 0.2em; } h2 { margin-top: 1.8em; font-size: 1.2em;
  border-bottom: 1px solid #ddd; }
.sub { color: #666; margin-top: 0; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 13px; }
th, td { border: 1px solid #ddd; padding: 3px 8px; text-align: left; }
th { background: #f4f4f4; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
figure { margin: 1.2em 0; } figure img { max-width: 100%; height: auto; display: block; }
figcaption { color: #444; font-size: 13px; max-width: 60em; }
figcaption a { margin-right: 0.5em; }
.fail { color: #b00; } .ok { color: #070; }
"""

# Counts the figures whose image decoded and has a non-zero size, and any script error, into
# body attributes (data-figures-ok, data-errors) and the title.
CHECK = """
(function () {
  var errors = 0;
  window.addEventListener('error', function () { errors += 1; }, true);
  window.addEventListener('load', function () {
    var ok = 0;
    document.querySelectorAll('figure.fig').forEach(function (f) {
      var img = f.querySelector('img');
      var r = img ? img.getBoundingClientRect() : null;
      if (img && img.complete && img.naturalWidth > 0 && r.width > 0 && r.height > 0) ok += 1;
      else { f.setAttribute('data-broken', '1'); errors += 1; }
    });
    document.body.setAttribute('data-figures-ok', String(ok));
    document.body.setAttribute('data-errors', String(errors));
    document.title += ' [' + ok + '/' + document.body.getAttribute('data-figures') + ' figures]';
  });
})();
"""


def esc(text):
    return html.escape(str(text), quote=True)


def table(header, rows, numeric=()):
    """An HTML table; cells are escaped unless they are Raw."""
    out = ["<table>"]
    if header:
        out.append("<tr>" + "".join(f"<th>{esc(h)}</th>" for h in header) + "</tr>")
    for row in rows:
        cells = []
        for i, c in enumerate(row):
            cls = ' class="num"' if i in numeric else ""
            cells.append(f"<td{cls}>{c.html if isinstance(c, Raw) else esc(c)}</td>")
        out.append("<tr>" + "".join(cells) + "</tr>")
    out.append("</table>")
    return "\n".join(out)


class Raw:
    """Markup that table() puts in as it is."""

    def __init__(self, markup):
        self.html = markup


def link(href, text):
    return Raw(f'<a href="{esc(href)}">{esc(text)}</a>')


def figure(fig):
    links = " ".join(f'<a href="{esc(f)}">{esc(os.path.splitext(f)[1][1:].upper())}</a>'
                     for f in fig.files)
    return (f'<figure class="fig" id="fig-{esc(fig.name)}">'
            f'<img alt="{esc(fig.name)}" src="{fig.data_uri()}">'
            f"<figcaption>{esc(fig.caption)} {links}</figcaption></figure>")


def render(title, subtitle, sections, figures):
    """sections: (heading, markup) in order; a markup may contain figure() output."""
    body = [f"<h1>{esc(title)}</h1>", f'<p class="sub">{esc(subtitle)}</p>']
    for heading, markup in sections:
        body.append(f"<h2>{esc(heading)}</h2>")
        body.append(markup)
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
            f'<meta http-equiv="Content-Security-Policy" content="{CSP}">\n'
            f"<title>{esc(title)}</title>\n<style>{CSS}</style>\n"
            f"<script>{CHECK}</script>\n</head>\n"
            f'<body data-figures="{len(figures)}">\n' + "\n".join(body) + "\n</body></html>\n")


def write(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)
