//! Suggestions for unknown keys: the same quantity in another unit (`length_mm` → `length_m`),
//! a key without its unit (`intensity` → the two accepted keys), or a near-miss spelling.

/// Unit suffixes of key names, longest first, with the unit's name where a key of the
/// schema uses it.
const UNITS: &[(&str, Option<&str>)] = &[
    ("mw_per_cm2", Some("intensities are in W/m² or mW/cm²")),
    ("w_per_cm2", None),
    ("kg_per_m3", Some("densities are in kg/m³")),
    ("g_per_cm3", None),
    ("w_per_m2", Some("intensities are in W/m² or mW/cm²")),
    ("m_per_s2", Some("accelerations are in m/s²")),
    ("a_per_m", Some("magnetizations are in A/m")),
    ("per_min", None),
    ("per_ms", None),
    ("per_s", Some("rates are in 1/s")),
    ("per_h", None),
    ("gauss", None),
    ("khz", None),
    ("kpa", None),
    ("mpa", None),
    ("min", None),
    ("deg", Some("angles are in degrees")),
    ("rad", None),
    ("cm", None),
    ("mm", None),
    ("um", None),
    ("nm", None),
    ("km", None),
    ("ms", None),
    ("mt", None),
    ("hz", Some("frequencies are in hertz")),
    ("pa", Some("moduli are in pascals")),
    ("m", Some("lengths are in metres")),
    ("s", Some("times are in seconds")),
    ("h", None),
    ("t", Some("magnetic fields are in tesla")),
    ("g", None),
];

/// A hint for a serde message, when it reports an unknown field and a better key exists.
pub(crate) fn hint(message: &str) -> Option<String> {
    let rest = message.split_once("unknown field `")?.1;
    let (unknown, rest) = rest.split_once('`')?;
    let expected = rest.split_once("expected")?.1;
    let known: Vec<&str> = expected.split('`').skip(1).step_by(2).collect();
    hint_for(unknown, &known)
}

/// A hint for the unknown key `unknown` among the accepted keys `known`.
pub(crate) fn hint_for(unknown: &str, known: &[&str]) -> Option<String> {
    let lower = unknown.to_ascii_lowercase();
    let (stem, _) = split_unit(&lower);
    let same_stem: Vec<&str> = known
        .iter()
        .copied()
        .filter(|k| *k != unknown && split_unit(k).0 == stem)
        .collect();
    match same_stem.as_slice() {
        [] => {}
        [one] => {
            return Some(match split_unit(one).1 {
                Some((_, Some(quantity))) => format!("{quantity}: use `{one}`"),
                _ => format!("did you mean `{one}`?"),
            });
        }
        many => {
            let list: Vec<String> = many.iter().map(|k| format!("`{k}`")).collect();
            return Some(format!("give exactly one of {}", list.join(" or ")));
        }
    }
    known
        .iter()
        .map(|k| (edit_distance(&lower, k), *k))
        .filter(|(d, _)| *d <= 2)
        .min()
        .map(|(_, k)| format!("did you mean `{k}`?"))
}

/// `length_mm` → (`length`, mm); `direction` → (`direction`, none).
fn split_unit(key: &str) -> (&str, Option<(&'static str, Option<&'static str>)>) {
    for &(unit, quantity) in UNITS {
        if let Some(stem) = key.strip_suffix(unit).and_then(|s| s.strip_suffix('_'))
            && !stem.is_empty()
        {
            return (stem, Some((unit, quantity)));
        }
    }
    (key, None)
}

/// Levenshtein distance, for near-miss spellings.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let next = (row[j + 1] + 1)
                .min(row[j] + 1)
                .min(diagonal + usize::from(ca != *cb));
            diagonal = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn other_unit_points_to_the_si_key() {
        let known = ["kind", "length_m", "width_m"];
        assert_eq!(
            hint_for("length_mm", &known).unwrap(),
            "lengths are in metres: use `length_m`"
        );
        assert_eq!(
            hint_for("dt_ms", &["dt_s", "chemistry_dt_s"]).unwrap(),
            "times are in seconds: use `dt_s`"
        );
    }

    #[test]
    fn bare_stem_lists_the_accepted_keys() {
        let known = ["name", "intensity_w_per_m2", "intensity_mw_per_cm2"];
        assert_eq!(
            hint_for("intensity", &known).unwrap(),
            "give exactly one of `intensity_w_per_m2` or `intensity_mw_per_cm2`"
        );
    }

    #[test]
    fn near_miss_and_nothing() {
        assert_eq!(
            hint_for("segmnts", &["segments"]).unwrap(),
            "did you mean `segments`?"
        );
        assert_eq!(hint_for("colour", &["segments"]), None);
    }

    #[test]
    fn parses_serde_messages() {
        let msg = "robot: unknown field `length_mm`, expected one of `kind`, `length_m` at line 5 column 3";
        assert_eq!(hint(msg).unwrap(), "lengths are in metres: use `length_m`");
        assert_eq!(hint("missing field `name`"), None);
    }
}
