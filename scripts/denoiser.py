#!/usr/bin/env python3
"""Measures the denoisers of docs/denoiser.md: the error of the indirect light against the
whole-map gather, and the wall clock, after 1, 2, 4, 8 and 32 frames of
pipelines/converge_oidn.ron with the à-trous filter, Open Image Denoise, both and neither, in
the box and the two rooms; the seed's one-frame image with and without OIDN against its own
noise-free estimate (`rsm.sampler=full`) and the whole-map gather; and the frame-to-frame change
of a still view (flicker). Needs a build with the feature:

    OIDN_DIR="$(bash scripts/fetch_oidn.sh)" cargo build --release --bin bounce --features oidn
    python3 scripts/denoiser.py [--size 320x180] [--out docs/denoiser]

Writes OUT/table.md (the tables docs/denoiser.md quotes), OUT/results.json and OUT/plot.svg
(the sweep's error against frames and against the wall clock); `--plot-only` redraws the plot
from OUT/results.json.
"""
import argparse, json, os, re, subprocess, sys, tempfile

BIN = os.environ.get("BOUNCE", "target/release/bounce")
SCENES = {
    "box": "assets/scenes/cornell_box.ron",
    "skylight_interior": "assets/scenes/skylight_interior.ron",
    "occluder_room": "assets/scenes/occluder_room.ron",
}
# The indirect light is compared with a reference sampled at the pixels' centres, so the
# converging pipeline renders without its jitter and colour history (docs/antialiasing.md).
CENTRED = ["taa.enabled=false"]
CONFIGS = {
    "neither": CENTRED + ["denoise.enabled=false", "oidn.enabled=false"],
    "à-trous": CENTRED + ["oidn.enabled=false"],
    "OIDN": CENTRED + ["denoise.enabled=false"],
    "both": CENTRED,
}
COLOURS = {"neither": "#888888", "à-trous": "#1f77b4", "OIDN": "#d62728", "both": "#2ca02c"}
FRAMES = [1, 2, 4, 8, 32]


def render(tmp, pipeline, scene, size, sets, frames=None, view="indirect", name="x"):
    out = os.path.join(tmp, name + ".exr")
    report = os.path.join(tmp, name + ".json")
    cmd = [BIN, "render", "--pipeline", pipeline, "--scene", scene, "--size", size,
           "--view", view, "--out", out, "--report", report]
    if frames is not None:
        cmd += ["--frames", str(frames)]
    for s in sets:
        cmd += ["--set", s]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(cmd)}\n{done.stderr}")
    frames_ = json.load(open(report))["frames"]
    wall = sum(f["wall_ms"] for f in frames_)
    oidn = [s["ms"] for f in frames_ for s in f["ran"] if s["step"] == "oidn" and s.get("ms")]
    return out, wall, oidn


def compare(test, ref):
    done = subprocess.run([BIN, "compare", test, ref], capture_output=True, text=True)
    m = re.search(r"relative RMSE ([0-9.]+)", done.stdout)
    if done.returncode != 0 or not m:
        sys.exit(f"compare {test} {ref}: {done.stdout}{done.stderr}")
    return float(m.group(1))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", default="320x180")
    ap.add_argument("--out", default="docs/denoiser")
    ap.add_argument("--plot-only", action="store_true")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    if a.plot_only:
        with open(os.path.join(a.out, "results.json")) as f:
            write_plot(json.load(f), os.path.join(a.out, "plot.svg"))
        return
    tmp = tempfile.mkdtemp()
    results = {"size": a.size, "sweep": [], "seed": {}, "grid1": {}, "flicker": []}
    for scene, path in SCENES.items():
        ref, _, _ = render(tmp, "pipelines/rsm.ron", path, a.size, ["rsm.sampler=whole"],
                           name=f"ref_{scene}")
        # Untimed: a scene's first render compiles its shaders (Mesa caches them), seconds.
        render(tmp, "pipelines/converge_oidn.ron", path, a.size, CONFIGS["both"], frames=1,
               name="warm_up")
        for config, sets in CONFIGS.items():
            for n in FRAMES:
                img, wall, oidn = render(tmp, "pipelines/converge_oidn.ron", path, a.size,
                                         sets, frames=n, name="sweep")
                err = compare(img, ref)
                results["sweep"].append(dict(scene=scene, config=config, frames=n,
                                             error=err, wall_ms=wall, oidn_ms=oidn))
                print(f"{scene} {config} {n}: {err:.4f} {wall:.0f} ms", flush=True)
        if scene == "box":
            seed_full, _, _ = render(tmp, "pipelines/rsm.ron", path, a.size,
                                     ["rsm.sampler=full"], name="seed_full")
            # The seed's `paper` pattern is one for all pixels; `rotated` turns it per pixel.
            for label, pipeline, sets in [
                    ("seed (paper)", "pipelines/rsm.ron", ["rsm.sampler=paper"]),
                    ("seed (paper) + OIDN", "pipelines/rsm_oidn.ron", ["rsm.sampler=paper"]),
                    ("seed (rotated)", "pipelines/rsm.ron", ["rsm.sampler=rotated"]),
                    ("seed (rotated) + OIDN", "pipelines/rsm_oidn.ron", ["rsm.sampler=rotated"])]:
                img, wall, oidn = render(tmp, pipeline, path, a.size, sets, name="seed")
                results["seed"][label] = dict(vs_full=compare(img, seed_full),
                                              vs_whole=compare(img, ref), wall_ms=wall,
                                              oidn_ms=oidn)
            results["seed"]["full vs whole"] = compare(seed_full, ref)
            # One frame on a grid of every pixel (four times the default's samples and gather).
            for config in ["à-trous", "OIDN"]:
                img, wall, oidn = render(tmp, "pipelines/converge_oidn.ron", path, a.size,
                                         CONFIGS[config] + ["interp.factor=1"], frames=1,
                                         name="grid1")
                results["grid1"][config] = dict(error=compare(img, ref), wall_ms=wall,
                                                oidn_ms=oidn)
        # Flicker: how much a still view's indirect light changes from frame n to n + 1.
        for config in ["à-trous", "OIDN", "both", "neither"]:
            for n in [4, 8]:
                a_img, _, _ = render(tmp, "pipelines/converge_oidn.ron", path, a.size,
                                     CONFIGS[config], frames=n, name="f0")
                b_img, _, _ = render(tmp, "pipelines/converge_oidn.ron", path, a.size,
                                     CONFIGS[config], frames=n + 1, name="f1")
                results["flicker"].append(dict(scene=scene, config=config, frames=n,
                                               change=compare(b_img, a_img)))
    json.dump(results, open(os.path.join(a.out, "results.json"), "w"), indent=1,
              ensure_ascii=False)
    write_tables(results, os.path.join(a.out, "table.md"))
    write_plot(results, os.path.join(a.out, "plot.svg"))


def write_tables(r, path):
    lines = [f"Indirect light vs the whole-map gather (relative RMSE), {r['size']}, "
             "and the wall clock of all the frames (ms):", "",
             "| scene | denoiser | " + " | ".join(f"{n} fr." for n in FRAMES) + " |",
             "|---|---|" + "---:|" * len(FRAMES)]
    for scene in SCENES:
        for config in CONFIGS:
            cells = []
            for n in FRAMES:
                e = next(x for x in r["sweep"] if x["scene"] == scene and x["config"] == config
                         and x["frames"] == n)
                cells.append(f"{100 * e['error']:.1f}% / {e['wall_ms']:.0f}")
            lines.append(f"| {scene} | {config} | " + " | ".join(cells) + " |")
    s = r["seed"]
    lines += ["", "The seed's one frame (box):", "",
              "| | vs `rsm.sampler=full` | vs the whole map | wall clock (ms) |",
              "|---|---:|---:|---:|"]
    for label in [k for k in s if k != "full vs whole"]:
        x = s[label]
        lines.append(f"| {label} | {100 * x['vs_full']:.1f}% | {100 * x['vs_whole']:.1f}% | "
                     f"{x['wall_ms']:.0f} |")
    lines.append(f"| `rsm.sampler=full` itself | 0 | {100 * s['full vs whole']:.1f}% | |")
    lines += ["", "OIDN's own time a frame (the median over the sweep's frames of its step in "
              "`--report`, ms):", "", "| scene | OIDN | both |", "|---|---:|---:|"]
    for scene in SCENES:
        cells = []
        for config in ["OIDN", "both"]:
            ms = sorted(t for x in r["sweep"] if x["scene"] == scene and x["config"] == config
                        for t in x["oidn_ms"])
            cells.append(f"{ms[len(ms) // 2]:.0f}" if ms else "-")
        lines.append(f"| {scene} | " + " | ".join(cells) + " |")
    lines += ["", "One frame with `interp.factor=1` (every pixel on the grid), box:", "",
              "| denoiser | vs the whole map | wall clock (ms) |", "|---|---:|---:|"]
    for config, x in r.get("grid1", {}).items():
        lines.append(f"| {config} | {100 * x['error']:.1f}% | {x['wall_ms']:.0f} |")
    lines += ["", "Flicker: a still view's indirect light, frame n+1 against frame n "
              "(relative RMSE):", "", "| scene | denoiser | 4 -> 5 | 8 -> 9 |",
              "|---|---|---:|---:|"]
    for scene in SCENES:
        for config in ["neither", "à-trous", "OIDN", "both"]:
            c = [x["change"] for x in r["flicker"] if x["scene"] == scene
                 and x["config"] == config]
            lines.append(f"| {scene} | {config} | " + " | ".join(f"{100 * v:.1f}%" for v in c)
                         + " |")
    open(path, "w").write("\n".join(lines) + "\n")


def write_plot(r, path):
    """An SVG of the sweep, no plotting library needed: one column per scene; top, the error
    against the frames; bottom, against the wall clock of all the frames (both axes of frames
    and time logarithmic)."""
    import math
    pw, ph, left, top, gap = 300, 200, 60, 40, 70
    width = left + len(SCENES) * (pw + 40) + 20
    height = top + 2 * ph + gap + 90
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           'font-family="sans-serif" font-size="11">',
           f'<rect width="{width}" height="{height}" fill="white"/>']
    e_max = 5 * math.ceil(100 * max(x["error"] for x in r["sweep"]) / 5)
    walls = [x["wall_ms"] for x in r["sweep"]]
    t_lo = 10 ** math.floor(math.log10(min(walls)))
    t_hi = 10 ** math.ceil(math.log10(max(walls)))
    axes = [("frames", lambda x: math.log2(x["frames"]) / math.log2(FRAMES[-1]),
             [(n, str(n)) for n in FRAMES]),
            ("wall clock of all frames (s)",
             lambda x: math.log10(x["wall_ms"] / t_lo) / math.log10(t_hi / t_lo),
             [(t_lo * 10 ** k, f"{t_lo * 10 ** k / 1000:g}")
              for k in range(round(math.log10(t_hi / t_lo)) + 1)])]
    for col, scene in enumerate(SCENES):
        x0 = left + col * (pw + 40)
        for row, (label, fx, ticks) in enumerate(axes):
            y0 = top + row * (ph + gap)
            out.append(f'<rect x="{x0}" y="{y0}" width="{pw}" height="{ph}" fill="none" '
                       'stroke="black"/>')
            for e in range(0, e_max + 1, 10):
                y = y0 + ph * (1 - e / e_max)
                out.append(f'<line x1="{x0}" y1="{y:.1f}" x2="{x0 + pw}" y2="{y:.1f}" '
                           'stroke="#dddddd"/>')
                out.append(f'<text x="{x0 - 4}" y="{y + 4:.1f}" text-anchor="end">{e}%</text>')
            for value, text in ticks:
                t = fx({"frames": value, "wall_ms": value})
                x = x0 + pw * t
                out.append(f'<line x1="{x:.1f}" y1="{y0 + ph}" x2="{x:.1f}" y2="{y0 + ph + 4}" '
                           'stroke="black"/>')
                out.append(f'<text x="{x:.1f}" y="{y0 + ph + 16}" text-anchor="middle">'
                           f'{text}</text>')
            out.append(f'<text x="{x0 + pw / 2}" y="{y0 + ph + 32}" text-anchor="middle">'
                       f'{label}</text>')
            if row == 0:
                out.append(f'<text x="{x0 + pw / 2}" y="{y0 - 10}" text-anchor="middle" '
                           f'font-size="13">{scene}</text>')
            for config, colour in COLOURS.items():
                pts = sorted((x for x in r["sweep"] if x["scene"] == scene
                              and x["config"] == config), key=lambda x: x["frames"])
                xy = " ".join(f'{x0 + pw * fx(x):.1f},{y0 + ph * (1 - 100 * x["error"] / e_max):.1f}'
                              for x in pts)
                out.append(f'<polyline points="{xy}" fill="none" stroke="{colour}" '
                           'stroke-width="2"/>')
                for p in xy.split():
                    cx, cy = p.split(",")
                    out.append(f'<circle cx="{cx}" cy="{cy}" r="2.5" fill="{colour}"/>')
    out.append(f'<text transform="rotate(-90)" x="{-(top + ph)}" y="14" text-anchor="middle">'
               'indirect light vs the whole-map gather (relative RMSE)</text>')
    ly = height - 24
    for i, (config, colour) in enumerate(COLOURS.items()):
        lx = left + i * 120
        out.append(f'<line x1="{lx}" y1="{ly}" x2="{lx + 24}" y2="{ly}" stroke="{colour}" '
                   'stroke-width="2"/>')
        out.append(f'<text x="{lx + 30}" y="{ly + 4}">{config}</text>')
    out.append(f'<text x="{left + 4 * 120}" y="{ly + 4}">{r["size"]}, still view</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
