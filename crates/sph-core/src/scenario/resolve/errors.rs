//! Errors of the TOML parser and serde turned into located [`ConfigError`]s: a line and a key
//! path, and a "did you mean" suggestion for a misspelt key or variant.

use super::Ctx;
use crate::error::ConfigError;
use crate::scenario::locate::{KeyPath, Seg};

impl Ctx<'_> {
    /// Turn a TOML/serde error into a located [`ConfigError`].
    pub(super) fn locate_toml_error(&self, e: &toml::de::Error) -> ConfigError {
        let mut message = e.message().trim().to_string();
        let span = e.span();
        let mut line = span.as_ref().map(|s| self.loc.line_of(s.start));
        let mut key = span.as_ref().and_then(|s| self.loc.path_at(s.start));
        if message.is_empty() {
            // Some syntax errors come without a message (a control character in a comment, say):
            // say what stands at the error.
            let found = span.as_ref().and_then(|s| self.text.get(s.start..)).and_then(|t| t.chars().next());
            message = match found {
                Some(c) if c.is_control() && c != '\n' => {
                    format!("invalid TOML: control character U+{:04X} is not allowed here", c as u32)
                }
                Some(c) => format!("invalid TOML at `{}`", c.escape_debug()),
                None => "invalid TOML at the end of the text".into(),
            };
        }
        if let Some(unknown) = between(&message, "unknown field `", "`") {
            // Point at the misspelt key itself, and suggest the closest expected one.
            if let Some(s) = &span {
                let region = &self.text[s.start.min(self.text.len())..s.end.min(self.text.len())];
                if let Some(off) = find_key(region, &unknown) {
                    line = Some(self.loc.line_of(s.start + off));
                }
            }
            key = Some(match key {
                Some(k) if k.0.last() == Some(&Seg::Key(unknown.clone())) => k,
                Some(k) => k.key(&unknown),
                None => KeyPath::root().key(&unknown),
            });
            let expected = expected_names(&message);
            if let Some(best) = closest(&unknown, &expected) {
                message.push_str(&format!("; did you mean `{best}`?"));
            }
        } else if let Some(missing) = between(&message, "missing field `", "`") {
            key = Some(match key {
                Some(k) if k.0.last() == Some(&Seg::Key(missing.clone())) => k,
                Some(k) => k.key(&missing),
                None => KeyPath::root().key(&missing),
            });
        } else if let Some(variant) = between(&message, "unknown variant `", "`") {
            if let Some(best) = closest(&variant, &expected_names(&message)) {
                message.push_str(&format!("; did you mean `{best}`?"));
            }
        }
        ConfigError { file: self.file.clone(), line, key: key.map(|k| k.to_string()), message }
    }
}

fn between(s: &str, start: &str, end: &str) -> Option<String> {
    let a = s.find(start)? + start.len();
    let b = s[a..].find(end)? + a;
    Some(s[a..b].to_string())
}

/// Names listed after "expected" in a serde message (`expected one of `a`, `b``).
fn expected_names(message: &str) -> Vec<String> {
    let Some(pos) = message.find("expected") else { return Vec::new() };
    message[pos..].split('`').skip(1).step_by(2).map(str::to_string).collect()
}

/// The closest candidate by Jaro-Winkler similarity, when close enough to be a likely typo.
pub(super) fn closest(word: &str, candidates: &[String]) -> Option<String> {
    candidates
        .iter()
        .map(|c| (strsim::jaro_winkler(word, c), c))
        .filter(|(s, _)| *s > 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, c)| c.clone())
}

/// Offset of `key` written as a TOML key (followed by `=`) inside `region`.
fn find_key(region: &str, key: &str) -> Option<usize> {
    if key.is_empty() {
        // `'' = 1`: an empty key cannot be searched for (`find("")` matches everywhere and the
        // loop below would never advance).
        return None;
    }
    let mut from = 0;
    while let Some(i) = region[from..].find(key) {
        let at = from + i;
        let before_ok =
            at == 0 || !region.as_bytes()[at - 1].is_ascii_alphanumeric() && region.as_bytes()[at - 1] != b'_';
        let after = region[at + key.len()..].trim_start();
        if before_ok && after.starts_with('=') {
            return Some(at);
        }
        from = at + key.len();
    }
    None
}
