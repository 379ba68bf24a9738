//! The one range-check helper every part of the scene uses, and the collector of violations.

use std::fmt;

use super::error::Violation;

/// One end of an allowed interval.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Bound {
    /// The end value itself is excluded.
    Open(f64),
    /// The end value itself is allowed.
    Closed(f64),
    /// No limit (the value must still be finite).
    Unbounded,
}

/// An allowed interval of finite values, with its unit, for messages like `(0, 1] m`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Range {
    lo: Bound,
    hi: Bound,
    unit: &'static str,
    integer: bool,
    note: Option<&'static str>,
}

impl Range {
    pub(crate) const fn new(lo: Bound, hi: Bound, unit: &'static str) -> Self {
        Range {
            lo,
            hi,
            unit,
            integer: false,
            note: None,
        }
    }

    /// `(lo, hi]`
    pub(crate) const fn open_closed(lo: f64, hi: f64, unit: &'static str) -> Self {
        Self::new(Bound::Open(lo), Bound::Closed(hi), unit)
    }

    /// `[lo, hi]`
    pub(crate) const fn closed(lo: f64, hi: f64, unit: &'static str) -> Self {
        Self::new(Bound::Closed(lo), Bound::Closed(hi), unit)
    }

    /// `(lo, hi)`
    pub(crate) const fn open(lo: f64, hi: f64, unit: &'static str) -> Self {
        Self::new(Bound::Open(lo), Bound::Open(hi), unit)
    }

    /// `> 0`
    pub(crate) const fn positive(unit: &'static str) -> Self {
        Self::new(Bound::Open(0.0), Bound::Unbounded, unit)
    }

    /// `[-m, m]`, for coordinates and signed quantities.
    pub(crate) const fn symmetric(m: f64, unit: &'static str) -> Self {
        Self::closed(-m, m, unit)
    }

    /// Integers `lo..=hi`.
    pub(crate) const fn integer(lo: u32, hi: u32) -> Self {
        let mut r = Self::closed(lo as f64, hi as f64, "");
        r.integer = true;
        r
    }

    /// Explain a bound that comes from another key, e.g. "less than robot.thickness_m".
    pub(crate) const fn because(mut self, note: &'static str) -> Self {
        self.note = Some(note);
        self
    }

    /// Whether any finite value is allowed.
    fn is_any_finite(&self) -> bool {
        matches!((self.lo, self.hi), (Bound::Unbounded, Bound::Unbounded))
    }

    /// ` m`, or nothing for a dimensionless range.
    fn unit_suffix(&self) -> String {
        if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        }
    }

    pub(crate) fn contains(&self, x: f64) -> bool {
        let lo_ok = match self.lo {
            Bound::Open(lo) => x > lo,
            Bound::Closed(lo) => x >= lo,
            Bound::Unbounded => true,
        };
        let hi_ok = match self.hi {
            Bound::Open(hi) => x < hi,
            Bound::Closed(hi) => x <= hi,
            Bound::Unbounded => true,
        };
        x.is_finite() && lo_ok && hi_ok
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.integer {
            f.write_str("an integer ")?;
        }
        match (self.lo, self.hi) {
            (Bound::Unbounded, Bound::Unbounded) => f.write_str("finite")?,
            (Bound::Open(lo), Bound::Unbounded) => write!(f, "> {}", Num(lo))?,
            (Bound::Closed(lo), Bound::Unbounded) => write!(f, ">= {}", Num(lo))?,
            (Bound::Unbounded, Bound::Open(hi)) => write!(f, "< {}", Num(hi))?,
            (Bound::Unbounded, Bound::Closed(hi)) => write!(f, "<= {}", Num(hi))?,
            (lo, hi) => {
                let (open, lo) = bracket(lo, '(', '[');
                let (close, hi) = bracket(hi, ')', ']');
                write!(f, "in {open}{}, {}{close}", Num(lo), Num(hi))?;
            }
        }
        f.write_str(&self.unit_suffix())?;
        if let Some(note) = self.note {
            write!(f, " ({note})")?;
        }
        Ok(())
    }
}

/// The bracket and value of an interval end (an unbounded end prints as ±inf).
fn bracket(b: Bound, open: char, closed: char) -> (char, f64) {
    match b {
        Bound::Open(v) => (open, v),
        Bound::Closed(v) => (closed, v),
        Bound::Unbounded => (open, f64::INFINITY),
    }
}

/// A number as a person would write it: `0.005`, `60`, `1e-7`, `1e5`, `NaN`, `inf`.
pub(crate) struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let a = x.abs();
        if x == 0.0 || !x.is_finite() || (1e-4..1e5).contains(&a) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

/// A vector as `[0, 0, 1]`.
pub(crate) struct Vector<'a>(pub &'a [f64]);

impl fmt::Display for Vector<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("[")?;
        for (i, x) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            write!(f, "{}", Num(*x))?;
        }
        f.write_str("]")
    }
}

/// Euclidean norm, safe against overflow of the squares.
pub(crate) fn norm(v: &[f64; 3]) -> f64 {
    let scale = v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if scale == 0.0 || !scale.is_finite() {
        return scale;
    }
    scale * v.iter().map(|x| (x / scale).powi(2)).sum::<f64>().sqrt()
}

/// `v / |v|`, or `None` for the zero vector.
pub(crate) fn normalised(v: &[f64; 3]) -> Option<[f64; 3]> {
    let n = norm(v);
    (n > 0.0 && n.is_finite()).then(|| v.map(|x| x / n))
}

pub(crate) fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Walks the scene, remembering the key path, and collects every violation found.
#[derive(Debug, Default)]
pub(crate) struct Checker {
    path: Vec<String>,
    violations: Vec<Violation>,
}

impl Checker {
    /// Check the keys of a sub-section (`robot`, `lights[2]`, ...).
    pub(crate) fn within<R>(
        &mut self,
        key: impl Into<String>,
        f: impl FnOnce(&mut Self) -> R,
    ) -> R {
        self.path.push(key.into());
        let r = f(self);
        self.path.pop();
        r
    }

    /// The full key path of `name` in the current section.
    pub(crate) fn key(&self, name: &str) -> String {
        let mut parts = self.path.clone();
        if !name.is_empty() {
            parts.push(name.to_string());
        }
        parts.join(".")
    }

    /// Record a problem with `name` (an empty name means the current section).
    pub(crate) fn fail(&mut self, name: &str, value: Option<String>, problem: impl Into<String>) {
        self.violations.push(Violation {
            key: self.key(name),
            value,
            problem: problem.into(),
        });
    }

    /// The range check: `value` must be finite and inside `range`. Returns whether it was.
    pub(crate) fn range(&mut self, name: &str, value: f64, range: Range) -> bool {
        let ok = range.contains(value);
        if !ok {
            let problem = match (value.is_finite(), range.is_any_finite()) {
                (false, true) => format!("must be a finite number{}", range.unit_suffix()),
                (false, false) => format!("must be a finite number {range}"),
                (true, _) => format!("must be {range}"),
            };
            self.fail(name, Some(Num(value).to_string()), problem);
        }
        ok
    }

    /// The range check on an integer count.
    pub(crate) fn count(&mut self, name: &str, value: u32, lo: u32, hi: u32) -> bool {
        self.range(name, f64::from(value), Range::integer(lo, hi))
    }

    /// The range check on each component, reported as `name[i]`.
    pub(crate) fn components(&mut self, name: &str, v: &[f64], range: Range) -> bool {
        v.iter().enumerate().fold(true, |ok, (i, x)| {
            self.range(&format!("{name}[{i}]"), *x, range) && ok
        })
    }

    /// Finite components and a magnitude `|v|` within `[0, max]` (unit `unit`).
    pub(crate) fn magnitude(
        &mut self,
        name: &str,
        v: &[f64; 3],
        max: f64,
        unit: &'static str,
    ) -> bool {
        if !self.components(
            name,
            v,
            Range::new(Bound::Unbounded, Bound::Unbounded, unit),
        ) {
            return false;
        }
        let n = norm(v);
        let ok = n <= max;
        if !ok {
            let problem = format!("magnitude {} {unit} must be <= {} {unit}", Num(n), Num(max));
            self.fail(name, Some(Vector(v).to_string()), problem);
        }
        ok
    }

    /// A finite, non-zero direction; normalised in place. Returns whether it was valid.
    pub(crate) fn direction(&mut self, name: &str, v: &mut [f64; 3]) -> bool {
        if !self.components(name, v, Range::new(Bound::Unbounded, Bound::Unbounded, "")) {
            return false;
        }
        match normalised(v) {
            Some(unit) => {
                *v = unit;
                true
            }
            None => {
                self.fail(
                    name,
                    Some(Vector(v).to_string()),
                    "must be a non-zero vector",
                );
                false
            }
        }
    }

    /// The violations found, in the order checked.
    pub(crate) fn finish(self) -> Vec<Violation> {
        self.violations
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_print_like_maths() {
        assert_eq!(Range::open_closed(0.0, 1.0, "m").to_string(), "in (0, 1] m");
        assert_eq!(
            Range::open_closed(1e-7, 1.0, "s").to_string(),
            "in (1e-7, 1] s"
        );
        assert_eq!(
            Range::closed(0.0, 1e6, "W/m²").to_string(),
            "in [0, 1e6] W/m²"
        );
        assert_eq!(Range::positive("Pa").to_string(), "> 0 Pa");
        assert_eq!(
            Range::integer(1, 2000).to_string(),
            "an integer in [1, 2000]"
        );
    }

    #[test]
    fn range_check_rejects_non_finite_and_names_the_key() {
        let mut c = Checker::default();
        c.within("robot", |c| {
            assert!(c.range("length_m", 0.5, Range::open_closed(0.0, 1.0, "m")));
            assert!(!c.range("length_m", f64::NAN, Range::open_closed(0.0, 1.0, "m")));
        });
        let v = c.finish();
        assert_eq!(v.len(), 1);
        assert_eq!(
            v[0].to_string(),
            "robot.length_m = NaN: must be a finite number in (0, 1] m"
        );
    }

    #[test]
    fn norm_survives_huge_components() {
        assert!((norm(&[3e200, 4e200, 0.0]) / 5e200 - 1.0).abs() < 1e-15);
        assert_eq!(normalised(&[0.0, 0.0, 0.0]), None);
    }
}
