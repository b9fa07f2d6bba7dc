"""One report, two renderings: the trace tool builds the report as a list of blocks and this writes it as
Markdown and as a self-contained HTML page (same content, so the two cannot disagree).

Blocks: ("h", level, text), ("p", text), ("list", [text]), ("table", [header], [[cell]]),
("img", relative path, caption), ("pre", text).
"""

import html


def md_cell(value):
    return str(value).replace("|", "\\|").replace("\n", "<br>")


def to_markdown(blocks):
    out = []
    for block in blocks:
        kind = block[0]
        if kind == "h":
            out.append("#" * block[1] + " " + block[2])
        elif kind == "p":
            out.append(block[1])
        elif kind == "list":
            out.append("\n".join(f"- {item}" for item in block[1]) if block[1] else "- none")
        elif kind == "table":
            header, rows = block[1], block[2]
            lines = ["| " + " | ".join(md_cell(h) for h in header) + " |", "|" + " --- |" * len(header)]
            lines += ["| " + " | ".join(md_cell(c) for c in row) + " |" for row in rows]
            out.append("\n".join(lines))
        elif kind == "img":
            out.append(f"![{block[2]}]({block[1]})")
        elif kind == "pre":
            out.append("```\n" + block[1] + "\n```")
    return "\n\n".join(out) + "\n"


STYLE = """body{font-family:sans-serif;margin:2em;max-width:120em}table{border-collapse:collapse;margin:.5em 0}
td,th{border:1px solid #999;padding:2px 6px;vertical-align:top;font-size:90%}th{background:#eee}
.PASSED,.pass,.met{background:#dfd}.FAILED,.fail,.NOT,.INTERFACE,.gap{background:#fdd}.NOTRUN{background:#ffd}
img{max-width:100%;border:1px solid #ccc}pre{background:#f6f6f6;padding:.5em}"""


def verdict_class(cell):
    word = str(cell).split(" ")[0].replace("-", "")
    known = ("PASSED", "FAILED", "NOT", "INTERFACE", "pass", "fail", "met", "gap")
    return f' class="{word}"' if word in known else ""


def to_html(blocks, title):
    out = [f"<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>{html.escape(title)}</title>"
           f"<style>{STYLE}</style></head><body>"]
    for block in blocks:
        kind = block[0]
        if kind == "h":
            out.append(f"<h{block[1]}>{html.escape(block[2])}</h{block[1]}>")
        elif kind == "p":
            out.append(f"<p>{html.escape(block[1])}</p>")
        elif kind == "list":
            items = block[1] or ["none"]
            out.append("<ul>" + "".join(f"<li>{html.escape(str(i))}</li>" for i in items) + "</ul>")
        elif kind == "table":
            rows = ["<tr>" + "".join(f"<th>{html.escape(str(h))}</th>" for h in block[1]) + "</tr>"]
            rows += ["<tr>" + "".join(f"<td{verdict_class(c)}>{html.escape(str(c)).replace(chr(10), '<br>')}</td>"
                                      for c in row) + "</tr>" for row in block[2]]
            out.append("<table>" + "".join(rows) + "</table>")
        elif kind == "img":
            out.append(f"<figure><img src=\"{html.escape(block[1])}\" alt=\"{html.escape(block[2])}\">"
                       f"<figcaption>{html.escape(block[2])}</figcaption></figure>")
        elif kind == "pre":
            out.append(f"<pre>{html.escape(block[1])}</pre>")
    out.append("</body></html>")
    return "\n".join(out) + "\n"
