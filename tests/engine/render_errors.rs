//! `bounce render` on bad input: an OBJ that does not parse, out-of-range indices, NaN positions,
//! a missing texture, an unknown view, a zero size. One clear error naming the culprit, exit
//! status 1, no panic — and nothing written.

use crate::common::run::{assert_refused_writing_nothing, render};
use crate::common::scratch;
use std::path::{Path, PathBuf};
use std::process::Output;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write a fixture");
    path
}

/// Fails with status 1, stderr names every `culprit`, and no output file appears.
fn assert_refused(o: &Output, out: &Path, culprits: &[&str]) {
    assert_refused_writing_nothing(o, out, &out.display().to_string(), culprits);
}

const TRIANGLE: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

fn an_obj_that_does_not_parse() {
    let dir = scratch("parse");
    let obj = write(
        &dir,
        "broken.obj",
        "v 0 0 zero\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    );
    let out = dir.join("out.png");
    let o = render(&out, &["--scene", obj.to_str().expect("utf-8 path")]);
    assert_refused(&o, &out, &["broken.obj"]);
}

fn an_obj_with_an_out_of_range_index() {
    let dir = scratch("index");
    let obj = write(&dir, "index.obj", &format!("{TRIANGLE}f 1 2 7\n"));
    let out = dir.join("out.png");
    let o = render(&out, &["--scene", obj.to_str().expect("utf-8 path")]);
    assert_refused(&o, &out, &["index.obj", "7"]);
}

fn an_obj_with_a_nan_position() {
    let dir = scratch("nan");
    let obj = write(&dir, "nan.obj", "v 0 0 0\nv NaN 0 0\nv 0 1 0\nf 1 2 3\n");
    let out = dir.join("out.png");
    let o = render(&out, &["--scene", obj.to_str().expect("utf-8 path")]);
    assert_refused(&o, &out, &["nan.obj", "vertex 2"]);
}

fn an_obj_whose_texture_is_missing() {
    let dir = scratch("texture");
    write(
        &dir,
        "m.mtl",
        "newmtl painted\nKd 1 1 1\nmap_Kd missing.png\n",
    );
    let obj = write(
        &dir,
        "textured.obj",
        &format!("mtllib m.mtl\n{TRIANGLE}vt 0 0\nvt 1 0\nvt 0 1\nusemtl painted\nf 1/1 2/2 3/3\n"),
    );
    let out = dir.join("out.png");
    let o = render(&out, &["--scene", obj.to_str().expect("utf-8 path")]);
    assert_refused(&o, &out, &["missing.png"]);
}

fn an_unknown_view() {
    let dir = scratch("view");
    let out = dir.join("out.png");
    let o = render(&out, &["--view", "bogus"]);
    assert_refused(&o, &out, &["bogus", "final"]);
}

fn a_size_of_zero() {
    let dir = scratch("size");
    let out = dir.join("out.png");
    let o = render(&out, &["--size", "0x24"]);
    assert_refused(&o, &out, &["--size 0x24"]);
}

fn an_output_that_is_neither_png_nor_exr() {
    let dir = scratch("extension");
    let out = dir.join("out.jpg");
    let o = render(&out, &[]);
    assert_refused(&o, &out, &["out.jpg", ".png", ".exr"]);
}

tests!(
    Cpu: [
        an_obj_that_does_not_parse,
        an_obj_with_an_out_of_range_index,
        an_obj_with_a_nan_position,
        an_obj_whose_texture_is_missing,
        a_size_of_zero,
        an_output_that_is_neither_png_nor_exr,
    ],
    Gpu: [
        an_unknown_view,
    ],
);
