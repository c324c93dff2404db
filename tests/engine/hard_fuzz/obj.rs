//! Fuzzing the OBJ loader.

use super::*;

const OBJ_TOKENS: &[&str] = &[
    "v ",
    "vt ",
    "vn ",
    "f ",
    "o ",
    "g ",
    "s 1",
    "usemtl ",
    "mtllib ",
    "l 1 2",
    "p 1",
    "nan",
    "inf",
    "-inf",
    "1e39",
    "1e-45",
    "-0",
    "0",
    "1",
    "-1",
    "/",
    "//",
    " ",
    "\n",
    "\r\n",
    "\\\n",
    "#",
    "2147483647",
    "-2147483648",
    "4294967296",
    "99999999999999999999",
    "white",
    "red",
    "cornell_box.mtl",
    "nope.mtl",
    "../cornell_box.mtl",
    "f 1 2 3",
    "f -1 -2 -3",
    "f 1 1 1",
    "f 1/1/1 2/2/2 3/3/3",
    "f 1//1 2//1 3//1",
    "f 1 2 3 4 5 6 7 8",
    "f 0 0 0",
    "v 1e38 1e38 1e38",
    "v 0 0 0 0",
    "v 1 2 3 4 5 6",
    "vn 0 0 0",
    "vt nan nan",
    "usemtl\n",
    "é",
    "\u{0}",
];

fn check_obj(bytes: &[u8], file: &str) -> Result<(), TestCaseError> {
    let path = scene_dir().join(file);
    let name = path.display().to_string();
    std::fs::write(&path, bytes).expect("write the OBJ");
    match load_obj(&path) {
        Ok(obj) => {
            outcome(
                "obj",
                if obj.mesh.indices.is_empty() {
                    "loaded, empty"
                } else {
                    "loaded"
                },
            );
            check_mesh(&obj.mesh, obj.bounds.as_ref())?
        }
        Err(e) => {
            outcome("obj", "error");
            let message = e.to_string();
            // A broken MTL names the MTL (and the OBJ in parentheses); a missing texture names it.
            prop_assert!(
                message.contains(&name),
                "OBJ error that does not name the OBJ: {}",
                message
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    fn fuzz_obj_arbitrary_bytes(bytes in prop::collection::vec(any::<u8>(), 0..4096)) {
        check_obj(&bytes, "arbitrary.obj")?;
    }

    fn fuzz_obj_mutated(edits in edits(OBJ_TOKENS.len())) {
        // As text (invalid UTF-8 is replaced): raw bytes mostly stop at the UTF-8 check, which
        // the arbitrary-bytes property covers.
        let bytes = apply(&shipped("assets/cornell_box.obj"), &edits, OBJ_TOKENS);
        check_obj(text(&bytes).as_bytes(), "mutated.obj")?;
    }
}

tests!(Cpu: [
    fuzz_obj_arbitrary_bytes,
    fuzz_obj_mutated,
]);
