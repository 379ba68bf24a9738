//! Instants at a fixed rate of sim time (publishing, recording, tracing).

/// A schedule of instants `0, T, 2T, …` of sim time. A check that finds several instants
/// passed counts them as one (a slow caller skips, it does not burst).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Every {
    period_s: f64,
    next_s: f64,
}

/// Slack on `t ≥ next`, s: the instants are sums of steps and must not miss by rounding.
const SLACK_S: f64 = 1e-9;

impl Every {
    /// Every `1 / rate_hz` seconds.
    pub fn new(rate_hz: f64) -> Self {
        Self::period(1.0 / rate_hz)
    }

    /// Every `period_s` seconds.
    pub fn period(period_s: f64) -> Self {
        Every {
            period_s,
            next_s: 0.0,
        }
    }

    /// Whether an instant has come at `t_s` (then the next one is scheduled).
    pub fn due(&mut self, t_s: f64) -> bool {
        if t_s + SLACK_S < self.next_s {
            return false;
        }
        while self.next_s <= t_s + SLACK_S {
            self.next_s += self.period_s;
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn due_once_per_period_and_skips_missed_instants() {
        let mut e = Every::period(0.1);
        let due: Vec<bool> = [0.0, 0.05, 0.1, 0.15, 0.2, 0.55, 0.6]
            .iter()
            .map(|t| e.due(*t))
            .collect();
        assert_eq!(due, [true, false, true, false, true, true, true]);
    }
}
