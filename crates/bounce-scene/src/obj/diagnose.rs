//! tobj reports errors without line numbers and renumbers vertices; when something is wrong, the
//! OBJ text is scanned again to say where. The face-index scan also runs before tobj on every file
//! (tobj overflows on huge indices, see `load_obj`): one linear pass over the text.

use std::path::Path;
use std::str::FromStr;

use crate::error::SceneError;

const KINDS: [&str; 3] = ["vertex", "texture coordinate", "normal"];

/// Maps a tobj error to ours, with the offending line where one can be found.
pub(super) fn obj_error(path: &Path, text: &str, error: tobj::LoadError) -> SceneError {
    use tobj::LoadError::{FaceNormalOutOfBounds, FaceTexCoordOutOfBounds, FaceVertexOutOfBounds};
    let located = match error {
        FaceVertexOutOfBounds | FaceTexCoordOutOfBounds | FaceNormalOutOfBounds => {
            find_out_of_range(path, text)
        }
        _ => None,
    };
    located.unwrap_or_else(|| SceneError::ObjParse {
        path: path.to_path_buf(),
        reason: error.to_string(),
    })
}

/// The first face corner whose index names no element. Mirrors tobj's rules: indices are
/// 1-based, negative ones count back from the elements read so far, and a texture-coordinate or
/// normal index is ignored when the file has none of them (or it is 0).
pub(super) fn find_out_of_range(path: &Path, text: &str) -> Option<SceneError> {
    let mut total = [0usize; 3];
    for line in text.lines() {
        match line.split_whitespace().next() {
            Some("v") => total[0] += 1,
            Some("vt") => total[1] += 1,
            Some("vn") => total[2] += 1,
            _ => {}
        }
    }
    let mut seen = [0usize; 3];
    for (number, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => seen[0] += 1,
            Some("vt") => seen[1] += 1,
            Some("vn") => seen[2] += 1,
            Some("f") => {
                for corner in words {
                    for (kind, part) in corner.split('/').enumerate().take(3) {
                        let Ok(index) = part.parse::<i64>() else {
                            continue;
                        };
                        if kind > 0 && (total[kind] == 0 || index == 0) {
                            continue;
                        }
                        let (resolved, count) = if index < 0 {
                            (seen[kind] as i64 + index, seen[kind])
                        } else {
                            (index - 1, total[kind])
                        };
                        if resolved < 0 || resolved >= count as i64 {
                            return Some(SceneError::IndexOutOfRange {
                                path: path.to_path_buf(),
                                line: number + 1,
                                kind: KINDS[kind],
                                index,
                                count,
                            });
                        }
                    }
                }
            }
            _ => {}
        }
    }
    None
}

/// Names the OBJ vertex (its 1-based `v` number) whose position is `bad`. tobj's output only says
/// which of its renumbered vertices it is, which means nothing to someone editing the file.
pub(super) fn non_finite_position(path: &Path, text: &str, bad: [f32; 3]) -> SceneError {
    let mut first_non_finite = None;
    let mut number = 0;
    for line in text.lines() {
        let mut words = line.split_whitespace();
        if words.next() != Some("v") {
            continue;
        }
        number += 1;
        let Some(p) = parse_position(words) else {
            continue;
        };
        if p.iter().all(|c| c.is_finite()) {
            continue;
        }
        if same(p, bad) {
            first_non_finite = Some(number);
            break;
        }
        first_non_finite.get_or_insert(number);
    }
    SceneError::NonFinitePosition {
        path: path.to_path_buf(),
        vertex: first_non_finite.unwrap_or(0),
        position: bad,
    }
}

/// A `v` line's position the way tobj reads it: x y z, optionally divided by a lone w (three more
/// values are a vertex colour).
fn parse_position<'a>(words: impl Iterator<Item = &'a str>) -> Option<[f32; 3]> {
    let values: Vec<f32> = words.map_while(|w| f32::from_str(w).ok()).take(6).collect();
    let xyz = [*values.first()?, *values.get(1)?, *values.get(2)?];
    Some(match values.len() {
        4 => xyz.map(|c| c / values[3]),
        _ => xyz,
    })
}

fn same(a: [f32; 3], b: [f32; 3]) -> bool {
    a.iter()
        .zip(b)
        .all(|(x, y)| *x == y || (x.is_nan() && y.is_nan()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_vertex_number_of_a_nan() {
        let text = "v 0 0 0\nv 1 0 0\nv inf 0 0\nv nan 0 1\nf 1 2 4\n";
        let err = non_finite_position(Path::new("x.obj"), text, [f32::NAN, 0.0, 1.0]);
        assert_eq!(
            err.to_string(),
            "x.obj: vertex 4 has a non-finite position (NaN, 0, 1)"
        );
    }

    #[test]
    fn finds_an_out_of_range_face_line() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 3\nf 1 2 9\n";
        let err = find_out_of_range(Path::new("x.obj"), text).unwrap();
        assert_eq!(
            err.to_string(),
            "x.obj:6: face refers to vertex 9, but there are only 3"
        );
    }

    #[test]
    fn relative_indices_count_back_from_what_was_read() {
        let text = "v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n";
        let err = find_out_of_range(Path::new("x.obj"), text).unwrap();
        assert!(
            err.to_string()
                .contains("x.obj:3: face refers to vertex -3"),
            "{err}"
        );
    }
}
