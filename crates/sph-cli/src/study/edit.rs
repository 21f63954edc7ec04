//! Changing a scenario's TOML text by dotted key paths, keeping its comments and layout.
//!
//! A path is a list of keys separated by dots. Inside an array of tables (`[[body]]`,
//! `[[material]]`, `[[wall]]`) the next step picks an element by its `name` or by its index:
//! `body.bar.spacing`, `material.armco_iron.eos.c0`, `wall.0.repulsive.r0`,
//! `sph.smoothing.factor`, `sph.time_step` (a whole inline table).

use toml_edit::{Array, DocumentMut, InlineTable, Item, TableLike, Value};

/// Convert a value read from the study file into an editable TOML value.
fn to_edit(v: &toml::Value) -> Value {
    match v {
        toml::Value::String(s) => Value::from(s.as_str()),
        toml::Value::Integer(i) => Value::from(*i),
        toml::Value::Float(f) => Value::from(*f),
        toml::Value::Boolean(b) => Value::from(*b),
        toml::Value::Datetime(d) => Value::from(d.to_string()),
        toml::Value::Array(a) => Value::Array(a.iter().map(to_edit).collect::<Array>()),
        toml::Value::Table(t) => {
            let mut it = InlineTable::new();
            for (k, v) in t {
                it.insert(k, to_edit(v));
            }
            Value::InlineTable(it)
        }
    }
}

/// The element of an array of tables (or of inline tables) named or numbered `sel`.
fn pick<'a>(item: &'a mut Item, sel: &str, at: &str) -> Result<&'a mut dyn TableLike, String> {
    let index = sel.parse::<usize>().ok();
    let named = |t: &dyn TableLike| t.get("name").and_then(|n| n.as_str()) == Some(sel);
    match item {
        Item::ArrayOfTables(a) => {
            let n = a.len();
            let k = match index {
                Some(k) if k < n => k,
                Some(k) => return Err(format!("`{at}` has {n} entries; there is no index {k}")),
                None => {
                    a.iter().position(|t| named(t)).ok_or_else(|| format!("no entry of `{at}` is named `{sel}`"))?
                }
            };
            Ok(a.get_mut(k).expect("index checked") as &mut dyn TableLike)
        }
        Item::Value(Value::Array(a)) => {
            let n = a.len();
            let k = match index {
                Some(k) if k < n => k,
                Some(k) => return Err(format!("`{at}` has {n} entries; there is no index {k}")),
                None => a
                    .iter()
                    .position(|v| v.as_inline_table().is_some_and(|t| named(t)))
                    .ok_or_else(|| format!("no entry of `{at}` is named `{sel}`"))?,
            };
            match a.get_mut(k) {
                Some(Value::InlineTable(t)) => Ok(t as &mut dyn TableLike),
                _ => Err(format!("`{at}` entry {k} is not a table")),
            }
        }
        _ => Err(format!("`{at}` is not an array of tables; `{sel}` cannot pick an entry")),
    }
}

/// The table that holds the last key of `segs`, walking from `table`.
fn parent<'a>(table: &'a mut dyn TableLike, segs: &[&str], done: String) -> Result<&'a mut dyn TableLike, String> {
    if segs.len() <= 1 {
        return Ok(table);
    }
    let key = segs[0];
    let here = if done.is_empty() { key.to_string() } else { format!("{done}.{key}") };
    let Some(item) = table.get_mut(key) else {
        return Err(format!("the scenario has no `{here}`; set the whole table instead"));
    };
    match item {
        Item::Table(_) | Item::Value(Value::InlineTable(_)) => {
            let t: &mut dyn TableLike = match item {
                Item::Table(t) => t,
                Item::Value(Value::InlineTable(t)) => t,
                _ => unreachable!(),
            };
            parent(t, &segs[1..], here)
        }
        Item::ArrayOfTables(_) | Item::Value(Value::Array(_)) => {
            let Some(sel) = segs.get(1) else {
                return Err(format!("`{here}` is an array; name an entry after it"));
            };
            let t = pick(item, sel, &here)?;
            parent(t, &segs[2..], format!("{here}.{sel}"))
        }
        _ => Err(format!("`{here}` is a value, not a table")),
    }
}

fn split(path: &str) -> Result<Vec<&str>, String> {
    let segs: Vec<&str> = path.split('.').collect();
    if segs.iter().any(|s| s.trim().is_empty()) {
        return Err(format!("`{path}` is not a dotted key path"));
    }
    Ok(segs)
}

/// Apply `set` (in order) and `unset` to a scenario's TOML text.
pub fn apply(text: &str, set: &[(String, toml::Value)], unset: &[String]) -> Result<String, String> {
    let mut doc: DocumentMut = text.parse().map_err(|e| format!("the base scenario is not valid TOML: {e}"))?;
    for path in unset {
        let segs = split(path)?;
        let t = parent(doc.as_table_mut(), &segs, String::new())?;
        let last = segs[segs.len() - 1];
        if t.remove(last).is_none() {
            return Err(format!("cannot remove `{path}`: the scenario has no such key"));
        }
    }
    for (path, value) in set {
        let segs = split(path)?;
        let t = parent(doc.as_table_mut(), &segs, String::new())?;
        let last = segs[segs.len() - 1];
        let v = to_edit(value);
        match t.get_mut(last) {
            // Keep the key's place (and its comment) when it exists.
            Some(item) => *item = Item::Value(v),
            None => {
                t.insert(last, Item::Value(v));
            }
        }
    }
    Ok(doc.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = r#"
name = "x"
[sph]
smoothing = { scheme = "constant", factor = 1.25 }
time_step = { scheme = "constant", dt = 3e-8 }

[[material]]
name = "iron"
eos = { type = "mie_gruneisen", rho0 = 7890.0 }
strength = { type = "von_mises", yield_stress = 1e8 }

[[body]]
name = "bar"
spacing = 0.64e-3 # the paper's resolution

[[wall]]
repulsive = { r0 = 0.32e-3 }
"#;

    fn v(s: &str) -> toml::Value {
        s.parse::<toml::Table>().unwrap()["v"].clone()
    }

    #[test]
    fn sets_through_tables_arrays_and_inline_tables() {
        let set = vec![
            ("body.bar.spacing".to_string(), v("v = 1.28e-3")),
            ("wall.0.repulsive.r0".to_string(), v("v = 0.64e-3")),
            ("sph.smoothing.factor".to_string(), v("v = 1.5")),
            ("sph.time_step".to_string(), v("v = { scheme = \"cfl\", courant = 0.3 }")),
            ("material.iron.eos.rho0".to_string(), v("v = 7800.0")),
        ];
        let out = apply(BASE, &set, &["material.iron.strength".to_string()]).unwrap();
        let t: toml::Table = out.parse().unwrap();
        assert_eq!(t["body"][0]["spacing"].as_float(), Some(1.28e-3));
        assert_eq!(t["wall"][0]["repulsive"]["r0"].as_float(), Some(0.64e-3));
        assert_eq!(t["sph"]["smoothing"]["factor"].as_float(), Some(1.5));
        assert_eq!(t["sph"]["time_step"]["scheme"].as_str(), Some("cfl"));
        assert!(t["sph"]["time_step"].get("dt").is_none());
        assert_eq!(t["material"][0]["eos"]["rho0"].as_float(), Some(7800.0));
        assert!(t["material"][0].get("strength").is_none());
        assert!(out.contains("[[body]]"), "layout kept:\n{out}");
    }

    #[test]
    fn removes_a_whole_array_of_tables() {
        let out = apply(BASE, &[], &["wall".to_string()]).unwrap();
        let t: toml::Table = out.parse().unwrap();
        assert!(t.get("wall").is_none());
    }

    #[test]
    fn bad_paths_are_explained() {
        let e = apply(BASE, &[("body.rod.spacing".into(), v("v = 1.0"))], &[]).unwrap_err();
        assert!(e.contains("no entry of `body` is named `rod`"), "{e}");
        let e = apply(BASE, &[("body.3.spacing".into(), v("v = 1.0"))], &[]).unwrap_err();
        assert!(e.contains("no index 3"), "{e}");
        let e = apply(BASE, &[("sph.heat.g1".into(), v("v = 0.1"))], &[]).unwrap_err();
        assert!(e.contains("no `sph.heat`"), "{e}");
        let e = apply(BASE, &[], &["sph.viscosity".into()]).unwrap_err();
        assert!(e.contains("no such key"), "{e}");
        let e = apply(BASE, &[("name.x".into(), v("v = 1"))], &[]).unwrap_err();
        assert!(e.contains("is a value"), "{e}");
        assert!(apply(BASE, &[("sph..x".into(), v("v = 1"))], &[]).is_err());
    }
}
