//! Where the items of a top-level list field start in a scene file's text, so that errors found
//! after parsing (a zero scale, a duplicate name) can name the line and column of the item, the
//! way RON's own syntax errors do. RON 0.12 keeps no spans in what it deserialises, hence this
//! small scanner; it runs on text RON has already parsed, so it only has to skip what can hide
//! brackets (strings, raw strings, characters, comments), not to reject anything.

/// A 1-based line and column (in characters), as RON's `Position`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LineCol {
    pub line: usize,
    pub col: usize,
}

/// The start of each item of the list `field: [..]` directly inside the top-level struct (for
/// `Scene(objects: [(..), (..)])`, the two `(`), in order. Empty when there is no such field.
pub fn list_items(text: &str, field: &str) -> Vec<LineCol> {
    let mut scanner = Scanner::new(text);
    let mut items = Vec::new();
    // Depth of the brackets around the cursor: 1 inside the top-level struct.
    let mut depth = 0usize;
    // The list's depth once `field: [` has been seen at depth 1.
    let mut list_depth: Option<usize> = None;
    let mut expecting_item = false;
    // The last identifier at depth 1 and whether a `:` followed it.
    let mut last_ident: Option<&str> = None;
    let mut after_colon = false;
    while let Some((start, c)) = scanner.next_token() {
        match c {
            '(' | '[' | '{' => {
                if expecting_item && Some(depth) == list_depth {
                    items.push(start);
                    expecting_item = false;
                }
                depth += 1;
                if c == '[' && depth == 2 && after_colon && last_ident == Some(field) {
                    list_depth = Some(depth);
                    expecting_item = true;
                }
                after_colon = false;
            }
            ')' | ']' | '}' => {
                if Some(depth) == list_depth {
                    // The list ends.
                    return items;
                }
                depth = depth.saturating_sub(1);
                after_colon = false;
            }
            ',' => {
                if Some(depth) == list_depth {
                    expecting_item = true;
                }
                after_colon = false;
                if depth == 1 {
                    last_ident = None;
                }
            }
            ':' => after_colon = depth == 1 && last_ident.is_some(),
            _ => {
                if expecting_item && Some(depth) == list_depth {
                    // An item that does not start with a bracket (a bare value).
                    items.push(start);
                    expecting_item = false;
                }
                if depth == 1 {
                    last_ident = scanner.last_word();
                }
                after_colon = false;
            }
        }
    }
    items
}

struct Scanner<'a> {
    text: &'a str,
    /// Byte offset of the next character.
    at: usize,
    line: usize,
    col: usize,
    word: Option<(usize, usize)>,
}

impl<'a> Scanner<'a> {
    fn new(text: &'a str) -> Self {
        Scanner {
            text,
            at: 0,
            line: 1,
            col: 1,
            word: None,
        }
    }

    fn peek(&self) -> Option<char> {
        self.text[self.at..].chars().next()
    }

    fn peek2(&self) -> Option<char> {
        self.text[self.at..].chars().nth(1)
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        self.at += c.len_utf8();
        if c == '\n' {
            self.line += 1;
            self.col = 1;
        } else {
            self.col += 1;
        }
        Some(c)
    }

    fn last_word(&self) -> Option<&'a str> {
        self.word.map(|(a, b)| &self.text[a..b])
    }

    /// The next punctuation character, or a placeholder `'w'` for a word, number, string or
    /// character literal, with where it starts. Whitespace and comments are skipped.
    fn next_token(&mut self) -> Option<(LineCol, char)> {
        loop {
            let c = self.peek()?;
            if c.is_whitespace() {
                self.bump();
            } else if c == '/' && self.peek2() == Some('/') {
                while self.peek().is_some_and(|c| c != '\n') {
                    self.bump();
                }
            } else if c == '/' && self.peek2() == Some('*') {
                self.block_comment();
            } else {
                break;
            }
        }
        let start = LineCol {
            line: self.line,
            col: self.col,
        };
        let c = self.peek()?;
        self.word = None;
        match c {
            '(' | ')' | '[' | ']' | '{' | '}' | ',' | ':' => {
                self.bump();
                Some((start, c))
            }
            '"' => {
                self.bump();
                self.quoted('"');
                Some((start, 'w'))
            }
            '\'' => {
                self.bump();
                self.quoted('\'');
                Some((start, 'w'))
            }
            'r' if matches!(self.peek2(), Some('"' | '#')) => {
                self.raw_string();
                Some((start, 'w'))
            }
            _ => {
                let from = self.at;
                while self
                    .peek()
                    .is_some_and(|c| !c.is_whitespace() && !"()[]{},:\"'/".contains(c))
                {
                    self.bump();
                }
                if self.at == from {
                    // A lone '/' or other stray character: step over it.
                    self.bump();
                }
                self.word = Some((from, self.at));
                Some((start, 'w'))
            }
        }
    }

    fn block_comment(&mut self) {
        // RON's block comments nest.
        let mut depth = 0usize;
        while let Some(c) = self.bump() {
            if c == '/' && self.peek() == Some('*') {
                self.bump();
                depth += 1;
            } else if c == '*' && self.peek() == Some('/') {
                self.bump();
                depth -= 1;
                if depth == 0 {
                    return;
                }
            }
        }
    }

    fn quoted(&mut self, quote: char) {
        while let Some(c) = self.bump() {
            if c == '\\' {
                self.bump();
            } else if c == quote {
                return;
            }
        }
    }

    fn raw_string(&mut self) {
        self.bump(); // r
        let mut hashes = 0;
        while self.peek() == Some('#') {
            self.bump();
            hashes += 1;
        }
        if self.bump() != Some('"') {
            return;
        }
        while let Some(c) = self.bump() {
            if c == '"' {
                let mut closing = 0;
                while closing < hashes && self.peek() == Some('#') {
                    self.bump();
                    closing += 1;
                }
                if closing == hashes {
                    return;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(line: usize, col: usize) -> LineCol {
        LineCol { line, col }
    }

    #[test]
    fn finds_each_item_of_the_named_list_only() {
        let text = "#![enable(implicit_some)]\nScene(\n    mesh: \"a.obj\",\n    lights: [(x: 1)],\n    objects: [\n        (name: \"a\", t: [(1, 2)]),\n        // a comment with ( and [\n        (name: \"b)],\"),\n    ],\n)";
        assert_eq!(list_items(text, "objects"), vec![at(6, 9), at(8, 9)]);
        assert_eq!(list_items(text, "lights"), vec![at(4, 14)]);
        assert_eq!(list_items(text, "missing"), vec![]);
    }

    #[test]
    fn a_nested_field_of_the_same_name_is_not_the_list() {
        let text = "(a: (objects: [(1)]), objects: [ /* (x) */ (2), r#\"(\"# ])";
        assert_eq!(list_items(text, "objects"), vec![at(1, 44), at(1, 49)]);
    }
}
