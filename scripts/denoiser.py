#!/usr/bin/env python3
"""Measures what docs/denoiser.md quotes beside `bounce sweep --denoisers` (the error and the
wall clock of the four denoisers after 1 to 32 frames, per scene): the seed's one-frame image
with and without OIDN against its own noise-free estimate (`rsm.sampler=full`) and the
whole-map gather; the default pipeline's one frame with OIDN, given different images and
settings, against the à-trous default after 8 frames (the issue's target), in the box, and the
rows that decide it in the two other scenes; and the frame-to-frame change of a still view
(flicker). Needs a build with the feature:

    OIDN_DIR="$(bash scripts/fetch_oidn.sh)" cargo build --release --bin bounce --features oidn
    python3 scripts/denoiser.py [--size 320x180] [--out docs/denoiser]

Writes OUT/table.md (the tables docs/denoiser.md quotes) and OUT/results.json.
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
# converge_oidn_frame.ron (those settings with a one-frame history, OIDN in place of the
# à-trous passes) and the same frame with the à-trous passes instead, in every scene:
# (name, frames, sets, pipeline).
FRAME = "pipelines/converge_oidn_frame.ron"
FULL = [
    ("converge_oidn_frame.ron (OIDN)", 1, [], FRAME),
    ("converge_oidn_frame.ron, à-trous instead", 1, ["oidn.enabled=false", "denoise.enabled=true"],
     FRAME),
]
SCENE_TARGET = [
    ("à-trous, 8 frames", 8, ["oidn.enabled=false"]),
    ("à-trous", 1, ["oidn.enabled=false"]),
    ("OIDN (on the grid, albedo and normal)", 1, ["denoise.enabled=false"]),
    ("OIDN, interp.factor=1 (full resolution)", 1, ["denoise.enabled=false", "interp.factor=1"]),
] + FULL
# The target: OIDN's one frame against the à-trous default's eight. Each variant: (its
# name, frames, sets beyond CENTRED and the map size of `bounce sweep --scenes`).
TARGET = [
    ("à-trous, 8 frames", 8, ["oidn.enabled=false"]),
    ("à-trous", 1, ["oidn.enabled=false"]),
    ("OIDN (on the grid, albedo and normal)", 1, ["denoise.enabled=false"]),
    ("both", 1, []),
    ("OIDN, quality balanced", 1, ["denoise.enabled=false", "oidn.quality=balanced"]),
    ("OIDN, quality fast", 1, ["denoise.enabled=false", "oidn.quality=fast"]),
    ("OIDN, no guides", 1, ["denoise.enabled=false", "oidn.albedo=false"]),
    ("OIDN, albedo only", 1, ["denoise.enabled=false", "oidn.normal=false"]),
    # The grid's edge pixels show their own full-resolution gather (edge.enabled), which
    # neither filter sees: off, they take the filtered grid's light.
    ("OIDN, edge.enabled=false", 1, ["denoise.enabled=false", "edge.enabled=false"]),
    ("both, edge.enabled=false", 1, ["edge.enabled=false"]),
    ("à-trous, edge.enabled=false", 1, ["oidn.enabled=false", "edge.enabled=false"]),
    ("à-trous, interp.factor=1", 1, ["oidn.enabled=false", "interp.factor=1"]),
    ("OIDN, interp.factor=1 (full resolution)", 1, ["denoise.enabled=false", "interp.factor=1"]),
    ("both, interp.factor=1", 1, ["interp.factor=1"]),
    ("OIDN, 128 VPLs", 1, ["denoise.enabled=false", "rsm.vpl_count=128"]),
    ("OIDN, 256 VPLs", 1, ["denoise.enabled=false", "rsm.vpl_count=256"]),
    ("OIDN, 512 VPLs (8 frames' samples)", 1, ["denoise.enabled=false", "rsm.vpl_count=512"]),
    ("OIDN, 512 VPLs, edge.enabled=false", 1,
     ["denoise.enabled=false", "rsm.vpl_count=512", "edge.enabled=false"]),
    ("à-trous, 512 VPLs", 1, ["oidn.enabled=false", "rsm.vpl_count=512"]),
    ("neither, 32 frames", 32, ["oidn.enabled=false", "denoise.enabled=false"]),
    ("à-trous, 32 frames", 32, ["oidn.enabled=false"]),
] + [
    # The default's 8 frames of samples in one, at every pixel: 128 VPLs per pixel on a grid
    # of every pixel (64 per grid texel of a quarter of the pixels, 8 times).
    ("OIDN, interp.factor=1, 128 VPLs", 1,
     ["denoise.enabled=false", "interp.factor=1", "rsm.vpl_count=128"]),
    ("OIDN, interp.factor=1, 96 VPLs", 1,
     ["denoise.enabled=false", "interp.factor=1", "rsm.vpl_count=96"]),
    ("both, interp.factor=1, 128 VPLs", 1, ["interp.factor=1", "rsm.vpl_count=128"]),
] + FULL
MAP = ["rsm.size=256"]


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
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    tmp = tempfile.mkdtemp()
    results = {"size": a.size, "seed": {}, "target": [], "flicker": []}
    for scene, path in SCENES.items():
        ref, _, _ = render(tmp, "pipelines/rsm.ron", path, a.size, ["rsm.sampler=whole"] + MAP,
                           name=f"ref_{scene}")
        # Untimed: a scene's first render compiles its shaders (Mesa caches them), seconds.
        render(tmp, "pipelines/converge_oidn.ron", path, a.size, CONFIGS["both"], frames=1,
               name="warm_up")
        if scene == "box":
            seed(tmp, path, a.size, results["seed"])
        for label, frames, sets, *pipeline in TARGET if scene == "box" else SCENE_TARGET:
            pipeline = pipeline[0] if pipeline else "pipelines/converge_oidn.ron"
            img, wall, oidn = render(tmp, pipeline, path, a.size, CENTRED + MAP + sets,
                                     frames=frames, name="target")
            results["target"].append(dict(scene=scene, label=label, frames=frames,
                                          error=compare(img, ref), wall_ms=wall, oidn_ms=oidn))
            print(f"{scene} {label}: {results['target'][-1]['error']:.4f}", flush=True)
        # Flicker: how much a still view's indirect light changes from frame n to n + 1.
        for config in ["à-trous", "OIDN", "both", "neither"]:
            for n in [4, 8]:
                a_img, _, _ = render(tmp, "pipelines/converge_oidn.ron", path, a.size,
                                     CONFIGS[config] + MAP, frames=n, name="f0")
                b_img, _, _ = render(tmp, "pipelines/converge_oidn.ron", path, a.size,
                                     CONFIGS[config] + MAP, frames=n + 1, name="f1")
                results["flicker"].append(dict(scene=scene, config=config, frames=n,
                                               change=compare(b_img, a_img)))
    json.dump(results, open(os.path.join(a.out, "results.json"), "w"), indent=1,
              ensure_ascii=False)
    write_tables(results, os.path.join(a.out, "table.md"))


def seed(tmp, path, size, out):
    """The seed's one frame with and without OIDN (its own map size: the seed's settings)."""
    seed_full, _, _ = render(tmp, "pipelines/rsm.ron", path, size, ["rsm.sampler=full"],
                             name="seed_full")
    whole, _, _ = render(tmp, "pipelines/rsm.ron", path, size, ["rsm.sampler=whole"],
                         name="seed_whole")
    # The seed's `paper` pattern is one for all pixels; `rotated` turns it per pixel.
    for label, pipeline, sets in [
            ("seed (paper)", "pipelines/rsm.ron", ["rsm.sampler=paper"]),
            ("seed (paper) + OIDN", "pipelines/rsm_oidn.ron", ["rsm.sampler=paper"]),
            ("seed (rotated)", "pipelines/rsm.ron", ["rsm.sampler=rotated"]),
            ("seed (rotated) + OIDN", "pipelines/rsm_oidn.ron", ["rsm.sampler=rotated"])]:
        img, wall, oidn = render(tmp, pipeline, path, size, sets, name="seed")
        out[label] = dict(vs_full=compare(img, seed_full), vs_whole=compare(img, whole),
                          wall_ms=wall, oidn_ms=oidn)
    out["full vs whole"] = compare(seed_full, whole)


def write_tables(r, path):
    s = r["seed"]
    lines = ["The seed's one frame (box):", "",
             "| | vs `rsm.sampler=full` | vs the whole map | wall clock (ms) |",
             "|---|---:|---:|---:|"]
    for label in [k for k in s if k != "full vs whole"]:
        x = s[label]
        lines.append(f"| {label} | {100 * x['vs_full']:.1f}% | {100 * x['vs_whole']:.1f}% | "
                     f"{x['wall_ms']:.0f} |")
    lines.append(f"| `rsm.sampler=full` itself | 0 | {100 * s['full vs whole']:.1f}% | |")
    lines += ["", f"The target, {r['size']}, `rsm.size=256` (relative RMSE against the "
              "whole-map gather; wall clock of all the frames; OIDN's step in `--report`):", "",
              "| scene | variant | frames | vs the whole map | wall clock (ms) | OIDN (ms) |",
              "|---|---|---:|---:|---:|---:|"]
    for x in r["target"]:
        oidn = f"{max(x['oidn_ms']):.0f}" if x["oidn_ms"] else "-"
        lines.append(f"| {x['scene']} | {x['label']} | {x['frames']} | "
                     f"{100 * x['error']:.2f}% | {x['wall_ms']:.0f} | {oidn} |")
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


if __name__ == "__main__":
    main()
