"""The report's index page: every figure embedded (PNG) with links to its
files, the tables, and a note for each figure that could not be made."""

import html
import os
import re

CSS = """
body { font-family: sans-serif; max-width: 60em; margin: 1em auto; padding: 0 1em; color: #222; }
h1 { font-size: 1.4em; } h2 { font-size: 1.15em; margin-top: 1.6em; }
figure { margin: 1em 0 2em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.9em; color: #333; }
table { border-collapse: collapse; font-size: 0.9em; margin: 0.5em 0; }
td, th { border: 1px solid #ccc; padding: 0.2em 0.6em; text-align: right; }
td:first-child, th:first-child { text-align: left; }
.skipped { background: #fff4e0; border-left: 4px solid #e69f00; padding: 0.4em 0.8em; margin: 0.6em 0; }
.note { font-size: 0.85em; color: #555; }
.wide { overflow-x: auto; max-width: 100%; }
"""


class IndexPage:
    def __init__(self, title, intro, base_dir):
        self.title = title
        self.intro = intro
        self.sections = []  # html fragments in order
        # Messages name files relative to the report's folder (no machine-specific paths on the page).
        self.prefixes = sorted({os.path.join(p, "") for p in (base_dir, os.path.abspath(base_dir))}, key=len,
                               reverse=True)

    def rel(self, text):
        for p in self.prefixes:
            text = text.replace(p, "")
        return text

    def table(self, heading, header, rows, note=None):
        out = [f"<h2>{html.escape(heading)}</h2>"]
        if note:
            out.append(f'<p class="note">{html.escape(self.rel(note))}</p>')
        out.append('<div class="wide"><table>')  # a table wider than the page scrolls, the page does not
        if header:
            out.append("<tr>" + "".join(f"<th>{html.escape(str(h))}</th>" for h in header) + "</tr>")
        for r in rows:
            out.append("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in r) + "</tr>")
        out.append("</table></div>")
        self.sections.append("\n".join(out))

    def figure(self, title, caption, files, notes=(), kept=None):
        """kept: why the files are an earlier report's (the figure's inputs are gone), shown instead of
        notes about this drawing."""
        png = next((f for f in files if f.endswith((".png", ".gif"))), None)
        links = " · ".join(f'<a href="{html.escape(f)}">{html.escape(os.path.splitext(f)[1][1:].upper())}</a>'
                           for f in files)
        out = [f"<h2>{html.escape(title)}</h2>", "<figure>"]
        if png:
            out.append(f'<a href="{html.escape(png)}"><img src="{html.escape(png)}" alt="{html.escape(title)}"></a>')
        out.append(f"<figcaption>{html.escape(caption)} Files: {links}.</figcaption>")
        for n in notes:
            out.append(f'<div class="skipped">Partly drawn: {html.escape(self.rel(n))}</div>')
        if kept:
            out.append(f'<div class="skipped">Not redrawn, kept from an earlier report: '
                       f'{html.escape(self.rel(kept))}</div>')
        out.append("</figure>")
        self.sections.append("\n".join(out))

    @staticmethod
    def css_width(path):
        """Display width of a figure in CSS pixels (96 per inch) from its pixel width and 300 dpi, so that a
        single-column figure shows half as wide as a double-column one (None when unknown)."""
        try:
            with open(path, "rb") as f:
                head = f.read(24)
        except OSError:
            return None
        if head[:8] == b"\x89PNG\r\n\x1a\n":
            return round(int.from_bytes(head[16:20], "big") * 96 / 300)
        if head[:6] in (b"GIF87a", b"GIF89a"):  # an animation at 100 dpi
            return round(int.from_bytes(head[6:8], "little") * 96 / 100)
        return None

    def skipped(self, title, reason):
        self.sections.append(f"<h2>{html.escape(title)}</h2>\n"
                             f'<div class="skipped">Not drawn: {html.escape(self.rel(reason))}</div>')

    def note(self, title, text):
        """A remark the reader must see (e.g. the compared runs differ in speed), styled like a skip."""
        self.sections.append(f"<h2>{html.escape(title)}</h2>\n"
                             f'<div class="skipped">{html.escape(self.rel(text))}</div>')

    def warnings(self, heading, items):
        """Warnings of the run the reader must see first: one box, one line each."""
        lis = "".join(f"<li>{html.escape(self.rel(w))}</li>" for w in items)
        self.sections.append(f'<h2>{html.escape(heading)}</h2>\n<div class="skipped"><ul>{lis}</ul></div>')

    def links(self, heading, items):
        lis = "".join(f'<li><a href="{html.escape(href)}">{html.escape(text)}</a></li>' for text, href in items)
        self.sections.append(f"<h2>{html.escape(heading)}</h2>\n<ul>{lis}</ul>")

    def write(self, path):
        out_dir = os.path.dirname(path)

        def sized(m):
            width = self.css_width(os.path.join(out_dir, html.unescape(m.group(1))))
            return m.group(0) + (f' width="{width}"' if width else "")

        body = re.sub(r'<img src="([^"]+)"', sized, "\n".join(self.sections))
        page = (f'<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
                f"<title>{html.escape(self.title)}</title>\n<style>{CSS}</style>\n</head>\n<body>\n"
                f"<h1>{html.escape(self.title)}</h1>\n<p>{self.intro}</p>\n{body}\n</body>\n</html>\n")
        tmp = path + ".tmp"
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(page)
        os.replace(tmp, path)
