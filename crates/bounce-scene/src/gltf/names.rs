//! glTF names (any UTF-8, not unique) as bounce's object and light names (`[A-Za-z0-9_]+`,
//! unique in the scene, since they name passes and resources).

use std::collections::HashSet;

/// Hands out unique names: each character outside `[A-Za-z0-9_]` becomes `_`, an empty name
/// the fallback, and a name already given gets `_2`, `_3`, ... appended.
#[derive(Default)]
pub struct Names {
    taken: HashSet<String>,
}

impl Names {
    /// Starts with `taken` already given (a scene file's other objects).
    pub fn with_taken(taken: impl IntoIterator<Item = String>) -> Self {
        Names {
            taken: taken.into_iter().collect(),
        }
    }

    pub fn unique(&mut self, name: Option<&str>, fallback: &str) -> String {
        let clean: String = name
            .unwrap_or("")
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '_' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        let base = if clean.is_empty() {
            fallback.to_owned()
        } else {
            clean
        };
        let mut candidate = base.clone();
        let mut n = 2;
        while self.taken.contains(&candidate) {
            candidate = format!("{base}_{n}");
            n += 1;
        }
        self.taken.insert(candidate.clone());
        candidate
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_cleaned_and_made_unique() {
        let mut names = Names::with_taken(["box".to_owned()]);
        assert_eq!(names.unique(Some("box"), "node0"), "box_2");
        assert_eq!(names.unique(Some("Wheel.L 01"), "node1"), "Wheel_L_01");
        assert_eq!(names.unique(Some(""), "node2"), "node2");
        assert_eq!(names.unique(None, "node2"), "node2_2");
    }
}
