//! Maps key paths to source lines (and source offsets to key paths) with `toml_edit`, which keeps
//! the spans that serde-based deserialisation discards. This is what lets every validation error
//! name its line.

use std::fmt;
use toml_edit::{ImDocument, TableLike};

/// One step of a key path.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Seg {
    /// A table key.
    Key(String),
    /// An index into an array (of tables).
    Index(usize),
}

/// A dotted key path such as `material[0].eos.rho0`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct KeyPath(pub Vec<Seg>);

impl KeyPath {
    /// The root.
    pub fn root() -> Self {
        KeyPath(Vec::new())
    }
    /// This path extended by a key.
    pub fn key(&self, k: &str) -> Self {
        let mut v = self.0.clone();
        v.push(Seg::Key(k.to_string()));
        KeyPath(v)
    }
    /// This path extended by an index.
    pub fn index(&self, i: usize) -> Self {
        let mut v = self.0.clone();
        v.push(Seg::Index(i));
        KeyPath(v)
    }
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (n, s) in self.0.iter().enumerate() {
            match s {
                // An empty key (`'' = 1`) is shown quoted, as TOML writes it.
                Seg::Key(k) if k.is_empty() && n == 0 => write!(f, "\"\"")?,
                Seg::Key(k) if k.is_empty() => write!(f, ".\"\"")?,
                Seg::Key(k) if n == 0 => write!(f, "{k}")?,
                Seg::Key(k) => write!(f, ".{k}")?,
                Seg::Index(i) => write!(f, "[{i}]")?,
            }
        }
        Ok(())
    }
}

/// A parsed document that answers "on which line is this key?".
pub struct Locator {
    doc: Option<ImDocument<String>>,
    line_starts: Vec<usize>,
}

impl Locator {
    /// Index a TOML text (an unparsable text gives a locator that knows no keys).
    pub fn new(text: &str) -> Self {
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        Locator { doc: ImDocument::parse(text.to_string()).ok(), line_starts }
    }

    /// 1-based line of a byte offset.
    pub fn line_of(&self, offset: usize) -> usize {
        match self.line_starts.binary_search(&offset) {
            Ok(i) => i + 1,
            Err(i) => i,
        }
    }

    /// The line of the deepest element of `path` that exists in the document (the key itself when
    /// present, else its closest existing parent, so a missing key points at its table).
    pub fn line(&self, path: &KeyPath) -> Option<usize> {
        let doc = self.doc.as_ref()?;
        self.line_in_table(doc.as_table(), &path.0)
    }

    fn line_in_table(&self, table: &dyn TableLike, rest: &[Seg]) -> Option<usize> {
        let mut cur: &dyn TableLike = table;
        let mut best: Option<usize> = None;
        for (n, seg) in rest.iter().enumerate() {
            let Seg::Key(k) = seg else { break };
            let Some((key, child)) = cur.get_key_value(k) else { break };
            if let Some(sp) = key.span().or_else(|| child.span()) {
                best = Some(sp.start);
            }
            if let Some(aot) = child.as_array_of_tables() {
                if let Some(Seg::Index(i)) = rest.get(n + 1) {
                    let Some(t) = aot.get(*i) else { break };
                    return self.line_in_table(t, &rest[n + 2..]).or(best.map(|o| self.line_of(o)));
                }
            }
            match child.as_table_like() {
                Some(t) => cur = t,
                None => break,
            }
        }
        best.map(|o| self.line_of(o))
    }

    /// The dotted path of the deepest key whose key or value contains `offset`.
    pub fn path_at(&self, offset: usize) -> Option<KeyPath> {
        let doc = self.doc.as_ref()?;
        find_in(doc.as_table(), offset).map(KeyPath)
    }
}

fn find_in(table: &dyn TableLike, offset: usize) -> Option<Vec<Seg>> {
    for (k, child) in table.iter() {
        let here = |rest: Vec<Seg>| {
            let mut v = vec![Seg::Key(k.to_string())];
            v.extend(rest);
            Some(v)
        };
        if let Some(aot) = child.as_array_of_tables() {
            for (i, t) in aot.iter().enumerate() {
                if let Some(p) = find_in(t, offset) {
                    let mut v = vec![Seg::Index(i)];
                    v.extend(p);
                    return here(v);
                }
            }
            continue;
        }
        if let Some(t) = child.as_table_like() {
            if let Some(p) = find_in(t, offset) {
                return here(p);
            }
        }
        let key_hit = table.key(k).and_then(|key| key.span()).is_some_and(|s| s.contains(&offset));
        let val_hit = child.span().is_some_and(|s| s.contains(&offset));
        if key_hit || val_hit {
            return here(Vec::new());
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "name = \"x\"\nend_time = 1.0\n\n[[material]]\nname = \"a\"\neos = { type = \"mie_gruneisen\", rho0 = 1.0 }\n\n[[material]]\nname = \"b\"\n[material.strength]\ntype = \"johnson_cook\"\nshear_modulus = 3.0\n";

    #[test]
    fn lines_of_keys() {
        let loc = Locator::new(TEXT);
        assert_eq!(loc.line(&KeyPath::root().key("end_time")), Some(2));
        let m0 = KeyPath::root().key("material").index(0);
        assert_eq!(loc.line(&m0.key("eos").key("rho0")), Some(6));
        let m1 = KeyPath::root().key("material").index(1);
        assert_eq!(loc.line(&m1.key("name")), Some(9));
        assert_eq!(loc.line(&m1.key("strength").key("shear_modulus")), Some(12));
        // A missing key points at its closest parent.
        assert_eq!(loc.line(&m1.key("strength").key("missing")), Some(10));
    }

    #[test]
    fn path_of_offset() {
        let loc = Locator::new(TEXT);
        let off = TEXT.find("rho0").unwrap();
        assert_eq!(loc.path_at(off).unwrap().to_string(), "material[0].eos.rho0");
        let off = TEXT.find("shear_modulus").unwrap();
        assert_eq!(loc.path_at(off).unwrap().to_string(), "material[1].strength.shear_modulus");
    }
}
