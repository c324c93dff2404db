#!/usr/bin/env python3
"""The oracle's table and plot for docs/effects.md, from what its test prints.

    cargo test --test engine -- effects_oracle:: --nocapture 2>&1 | tee oracle.log
    python3 scripts/effects_oracle.py oracle.log docs/effects

Writes oracle.md (every configuration's cost and converged error per scene; auto against the
oracle per budget) and oracle.svg (error against cost, a line per scene, the budgets marked).
Standard library only: the plot is SVG written by hand.
"""
import re
import sys
from pathlib import Path

CONFIG = re.compile(r"^\| assets/scenes/(\S+)\.ron \| (.+?) \| ([0-9.]+) \| ([0-9.]+)% \|$")
BUDGET = re.compile(
    r"^assets/scenes/(\S+)\.ron at ([0-9.]+)x: oracle (.+?) \(([0-9.]+)%\), "
    r"auto (.+?) \(([0-9.]+)%\), default ([0-9.]+)%$"
)
COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
           "#7f7f7f", "#bcbd22", "#17becf", "#393b79", "#637939", "#8c6d31", "#843c39"]


def parse(lines):
    configs, budgets = {}, {}
    for line in lines:
        line = line.strip()
        if m := CONFIG.match(line):
            configs.setdefault(m[1], []).append((m[2], float(m[3]), float(m[4])))
        elif m := BUDGET.match(line):
            budgets.setdefault(m[1], []).append(m.groups()[1:])
    return configs, budgets


def markdown(configs, budgets):
    out = ["| scene | configuration | frame / seed's | converged error |", "|---|---|---:|---:|"]
    for scene, rows in configs.items():
        for i, (name, x, err) in enumerate(rows):
            out.append(f"| {scene if i == 0 else ''} | {name} | {x:.2f} | {err:.2f}% |")
    out += ["", "| scene | budget | oracle | auto | default (no vis, 1) |", "|---|---|---|---|---:|"]
    for scene, rows in budgets.items():
        for x, best, best_err, auto, auto_err, default in rows:
            same = "same" if auto == best else f"{auto} ({auto_err}%)"
            out.append(f"| {scene} | {x}x | {best} ({best_err}%) | {same} | {default}% |")
    return "\n".join(out) + "\n"


def svg(configs):
    w, h, left, bottom, top, right = 900, 560, 70, 60, 30, 230
    xmax = max(x for rows in configs.values() for _, x, _ in rows)
    xmax = min(max(4.0, xmax), 8.0)
    ymax = max(err for rows in configs.values() for *_, err in rows)
    ymax = 10 * int(ymax / 10 + 1)
    px = lambda x: left + (min(x, xmax) / xmax) * (w - left - right)
    py = lambda y: h - bottom - (y / ymax) * (h - top - bottom)
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" '
             'font-family="sans-serif" font-size="12">',
             f'<rect width="{w}" height="{h}" fill="white"/>']
    for b in (1.0, 1.5, 2.5):
        parts.append(f'<line x1="{px(b)}" y1="{top}" x2="{px(b)}" y2="{h - bottom}" '
                     'stroke="#999" stroke-dasharray="4 3"/>')
        parts.append(f'<text x="{px(b) + 3}" y="{top + 12}" fill="#666">{b}x</text>')
    parts.append(f'<line x1="{left}" y1="{h - bottom}" x2="{w - right}" y2="{h - bottom}" stroke="black"/>')
    parts.append(f'<line x1="{left}" y1="{top}" x2="{left}" y2="{h - bottom}" stroke="black"/>')
    for i in range(int(xmax) + 1):
        parts.append(f'<text x="{px(i)}" y="{h - bottom + 16}" text-anchor="middle">{i}</text>')
    for y in range(0, ymax + 1, 10):
        parts.append(f'<text x="{left - 6}" y="{py(y) + 4}" text-anchor="end">{y}%</text>')
    parts.append(f'<text x="{(left + w - right) / 2}" y="{h - 18}" text-anchor="middle">'
                 f'frame / the seed\'s frame (320x180; beyond {xmax:g} drawn at the edge)</text>')
    parts.append(f'<text x="16" y="{(top + h - bottom) / 2}" text-anchor="middle" '
                 f'transform="rotate(-90 16 {(top + h - bottom) / 2})">converged error against the exact light</text>')
    for k, (scene, rows) in enumerate(configs.items()):
        c = COLOURS[k % len(COLOURS)]
        for vis in ("no vis", "vis"):
            pts = [(x, e) for name, x, e in rows if name.startswith(vis + ",")]
            path = " ".join(f"{px(x):.1f},{py(e):.1f}" for x, e in pts)
            dash = "" if vis == "vis" else ' stroke-dasharray="5 3"'
            parts.append(f'<polyline points="{path}" fill="none" stroke="{c}"{dash}/>')
            for x, e in pts:
                shape = (f'<circle cx="{px(x):.1f}" cy="{py(e):.1f}" r="3.5" fill="{c}"/>' if vis == "vis"
                         else f'<rect x="{px(x) - 3:.1f}" y="{py(e) - 3:.1f}" width="6" height="6" fill="{c}"/>')
                parts.append(shape)
        ly = top + 14 * k + 10
        parts.append(f'<rect x="{w - right + 12}" y="{ly - 8}" width="10" height="10" fill="{c}"/>')
        parts.append(f'<text x="{w - right + 28}" y="{ly + 1}">{scene}</text>')
    ly = top + 14 * len(configs) + 24
    parts.append(f'<text x="{w - right + 12}" y="{ly}">squares, dashed: no visibility</text>')
    parts.append(f'<text x="{w - right + 12}" y="{ly + 14}">dots, solid: visibility</text>')
    parts.append(f'<text x="{w - right + 12}" y="{ly + 28}">along a line: 1, 2, 3 bounces</text>')
    parts.append("</svg>")
    return "\n".join(parts) + "\n"


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: effects_oracle.py ORACLE_LOG OUT_DIR")
    configs, budgets = parse(Path(sys.argv[1]).read_text().splitlines())
    if not configs:
        sys.exit(f"{sys.argv[1]}: no oracle table in it (run the test with --nocapture)")
    out = Path(sys.argv[2])
    out.mkdir(parents=True, exist_ok=True)
    (out / "oracle.md").write_text(markdown(configs, budgets))
    (out / "oracle.svg").write_text(svg(configs))
    print(f"wrote {out / 'oracle.md'} and {out / 'oracle.svg'} ({len(configs)} scenes)")


if __name__ == "__main__":
    main()
