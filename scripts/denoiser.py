#!/usr/bin/env python3
"""Measures the denoisers of docs/denoiser.md: the error of the indirect light against the
whole-map gather, and the wall clock, after 1, 2, 4, 8 and 32 frames of
pipelines/converge_oidn.ron with the à-trous filter, Open Image Denoise, both and neither, in
the box and the two rooms; the seed's one-frame image with and without OIDN against its own
noise-free estimate (`rsm.sampler=full`) and the whole-map gather; and the frame-to-frame change
of a still view (flicker). Needs a build with the feature:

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
CONFIGS = {
    "neither": ["denoise.enabled=false", "oidn.enabled=false"],
    "à-trous": ["oidn.enabled=false"],
    "OIDN": ["denoise.enabled=false"],
    "both": [],
}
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
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    tmp = tempfile.mkdtemp()
    results = {"size": a.size, "sweep": [], "seed": {}, "flicker": []}
    for scene, path in SCENES.items():
        ref, _, _ = render(tmp, "pipelines/rsm.ron", path, a.size, ["rsm.sampler=whole"],
                           name=f"ref_{scene}")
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
