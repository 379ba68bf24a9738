//! `--set KEY=VALUE`: a change to a scene's YAML before it is parsed and validated, so a
//! sweep can vary any key of a shipped scene without copying the file.

use std::fmt;
use std::str::FromStr;

use serde_norway::{Mapping, Value};

/// One change: KEY is a dotted path of mapping keys and list indices
/// (`solver.dt_s`, `lights[0].intensity_mw_per_cm2`), VALUE any YAML (`0.008`,
/// `[0, 0, 1]`, `{kind: water}`). Missing mapping keys are added (the schema then says
/// whether they exist); list indices must be inside the list.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// KEY as given (trimmed), for messages and records.
    key: String,
    /// VALUE as given (trimmed), or as [`flow`] writes a value built in code.
    value_text: String,
    path: Vec<Step>,
    value: Value,
}

/// One step of a KEY path.
#[derive(Debug, Clone, PartialEq)]
enum Step {
    Key(String),
    Index(usize),
}

impl fmt::Display for Step {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Step::Key(k) => write!(f, ".{k}"),
            Step::Index(i) => write!(f, "[{i}]"),
        }
    }
}

impl fmt::Display for Override {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}={}", self.key, self.value_text)
    }
}

/// The changes as `KEY=VALUE, KEY=VALUE` (empty when there are none).
pub fn listed(changes: &[Override]) -> String {
    let texts: Vec<String> = changes.iter().map(|c| c.to_string()).collect();
    texts.join(", ")
}

/// `value` as one line of YAML flow style (`0.5`, `.inf`, `water`, `[0, 0, 1]`,
/// `{kind: water}`), which reads back as the same value.
fn flow(value: &Value) -> String {
    match value {
        Value::Null => "null".into(),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) => n.to_string(),
        Value::String(text) => {
            let plain = serde_norway::from_str::<Value>(text).ok();
            if plain.as_ref() == Some(value) && !text.contains([',', '[', ']', '{', '}']) {
                text.clone()
            } else {
                serde_json::to_string(text).unwrap_or_else(|_| format!("{text:?}"))
            }
        }
        Value::Sequence(items) => {
            let items: Vec<String> = items.iter().map(flow).collect();
            format!("[{}]", items.join(", "))
        }
        Value::Mapping(map) => {
            let entries: Vec<String> = map
                .iter()
                .map(|(k, v)| format!("{}: {}", flow(k), flow(v)))
                .collect();
            format!("{{{}}}", entries.join(", "))
        }
        Value::Tagged(tagged) => format!("{} {}", tagged.tag, flow(&tagged.value)),
    }
}

impl FromStr for Override {
    type Err = String;

    /// Errors say what is wrong with `text` (the caller names the flag and the text).
    fn from_str(text: &str) -> Result<Self, String> {
        let (key, value_text) = text
            .split_once('=')
            .ok_or("expected KEY=VALUE, e.g. solver.dt_s=0.008")?;
        let value =
            serde_norway::from_str(value_text).map_err(|e| format!("VALUE is not YAML: {e}"))?;
        Ok(Override {
            key: key.trim().to_string(),
            value_text: value_text.trim().to_string(),
            path: key_path(key)?,
            value,
        })
    }
}

/// The steps of KEY: dotted names, each with any list indices in brackets.
fn key_path(key: &str) -> Result<Vec<Step>, String> {
    let mut path = Vec::new();
    for part in key.trim().split('.') {
        let (name, mut indices) = part.split_at(part.find('[').unwrap_or(part.len()));
        if name.is_empty() {
            return Err(
                "every part of KEY needs a name, as in lights[0].intensity_mw_per_cm2".into(),
            );
        }
        path.push(Step::Key(name.to_string()));
        while !indices.is_empty() {
            let index = indices
                .strip_prefix('[')
                .and_then(|s| s.split_once(']'))
                .and_then(|(i, rest)| Some((i.parse::<usize>().ok()?, rest)));
            let Some((index, rest)) = index else {
                return Err("a list index is a whole number in brackets, as in lights[0]".into());
            };
            path.push(Step::Index(index));
            indices = rest;
        }
    }
    Ok(path)
}

impl Override {
    /// KEY (as in KEY=VALUE) set to `value`, shown in YAML flow style.
    pub fn new(key: &str, value: Value) -> Result<Self, String> {
        Ok(Override {
            key: key.trim().to_string(),
            value_text: flow(&value),
            path: key_path(key)?,
            value,
        })
    }

    /// Whether applying this change after `earlier` undoes it: the same key, or a key
    /// that holds `earlier`'s (`field` after `field.frequency_hz`).
    pub fn overwrites(&self, earlier: &Override) -> bool {
        earlier.path.starts_with(&self.path)
    }

    /// VALUE as written.
    pub fn value_text(&self) -> &str {
        &self.value_text
    }

    /// Apply to a scene's YAML document.
    pub(crate) fn apply(&self, document: &mut Value) -> Result<(), String> {
        let mut node = document;
        for (depth, step) in self.path.iter().enumerate() {
            let here = || {
                let mut at = String::new();
                for s in &self.path[..depth] {
                    at.push_str(&s.to_string());
                }
                at.trim_start_matches('.').to_string()
            };
            let fail = |why: String| format!("the change {self}: {why}");
            node = match step {
                Step::Key(key) => {
                    if node.is_null() {
                        *node = Value::Mapping(Mapping::new());
                    }
                    let Some(map) = node.as_mapping_mut() else {
                        return Err(fail(format!("{} is not a mapping of keys", here())));
                    };
                    map.entry(Value::String(key.clone())).or_insert(Value::Null)
                }
                Step::Index(index) => {
                    if node.is_null() {
                        return Err(fail(format!("{} is not in the scene", here())));
                    }
                    let Some(list) = node.as_sequence_mut() else {
                        return Err(fail(format!("{} is not a list", here())));
                    };
                    let last = list.len().checked_sub(1);
                    list.get_mut(*index).ok_or_else(|| {
                        fail(match last {
                            None => format!("{} is an empty list", here()),
                            Some(last) => {
                                format!("{} has no index {index} (indices 0 to {last})", here())
                            }
                        })
                    })?
                }
            };
        }
        *node = self.value.clone();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn applied(document: &str, change: &str) -> Result<String, String> {
        let mut doc: Value = serde_norway::from_str(document).unwrap();
        change.parse::<Override>()?.apply(&mut doc)?;
        Ok(serde_norway::to_string(&doc).unwrap())
    }

    #[test]
    fn keys_and_indices_reach_into_mappings_and_lists() {
        let doc = "solver: {dt_s: 0.004}\nlights: [{name: a, i: 1}, {name: b, i: 2}]\n";
        assert_eq!(
            applied(doc, "solver.dt_s=0.008").unwrap(),
            "solver:\n  dt_s: 0.008\nlights:\n- name: a\n  i: 1\n- name: b\n  i: 2\n"
        );
        assert!(
            applied(doc, "lights[1].i=5")
                .unwrap()
                .contains("- name: b\n  i: 5\n")
        );
        // A missing key is added, a whole value replaced by any YAML.
        assert!(
            applied(doc, "environment.medium={kind: water}")
                .unwrap()
                .ends_with("environment:\n  medium:\n    kind: water\n")
        );
        assert!(
            applied(doc, " solver.dt_s = [1, 2]")
                .unwrap()
                .starts_with("solver:\n  dt_s:\n  - 1\n  - 2\n")
        );
    }

    #[test]
    fn a_value_built_in_code_is_shown_as_yaml_that_reads_back_as_it() {
        for text in [
            "0.5",
            ".inf",
            "-.inf",
            "water",
            "\"0.5\"",
            "\"a, b\"",
            "[0, 0, 1]",
            "{kind: custom, density_kg_per_m3: 1}",
            "null",
            "true",
            "[[1, 2], [3]]",
        ] {
            let value: Value = serde_norway::from_str(text).unwrap();
            let change = Override::new("k", value.clone()).unwrap();
            let shown = change.value_text();
            assert_eq!(
                serde_norway::from_str::<Value>(shown).unwrap(),
                value,
                "{text} as {shown}"
            );
        }
        let inf = Override::new("k", serde_norway::from_str(".inf").unwrap()).unwrap();
        assert_eq!(inf.to_string(), "k=.inf");
    }

    #[test]
    fn a_bad_change_names_itself_and_the_part_that_failed() {
        let doc = "solver: {dt_s: 0.004}\nlights: [{name: a}]\n";
        assert_eq!(
            applied(doc, "solver.dt_s").unwrap_err(),
            "expected KEY=VALUE, e.g. solver.dt_s=0.008"
        );
        assert_eq!(
            applied(doc, "lights[2].name=b").unwrap_err(),
            "the change lights[2].name=b: lights has no index 2 (indices 0 to 0)"
        );
        assert_eq!(
            applied(doc, "solver.dt_s.x=1").unwrap_err(),
            "the change solver.dt_s.x=1: solver.dt_s is not a mapping of keys"
        );
        assert_eq!(
            applied(doc, "solver[0]=1").unwrap_err(),
            "the change solver[0]=1: solver is not a list"
        );
        assert_eq!(
            applied(doc, "lightz[0].name=b").unwrap_err(),
            "the change lightz[0].name=b: lightz is not in the scene"
        );
        assert_eq!(
            applied(doc, "lights[x].name=b").unwrap_err(),
            "a list index is a whole number in brackets, as in lights[0]"
        );
        assert_eq!(
            applied(doc, "solver..dt_s=1").unwrap_err(),
            "every part of KEY needs a name, as in lights[0].intensity_mw_per_cm2"
        );
        assert!(
            applied(doc, "solver.dt_s=[1")
                .unwrap_err()
                .starts_with("VALUE is not YAML: ")
        );
    }
}
