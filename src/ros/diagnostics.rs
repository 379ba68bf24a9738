//! One robot's diagnostic status (what `/diagnostics` carries, live and recorded).

use super::messages::{DiagnosticStatus, KeyValue};
use crate::sim::Simulation;

/// Commands a robot has accepted and rejected.
#[derive(Debug, Clone, Default)]
pub struct CommandTally {
    /// Accepted commands.
    pub accepted: u64,
    /// Rejected commands.
    pub rejected: u64,
    /// `rejected` at the last status report.
    reported: u64,
    /// `<input>: <reason>` of the last rejection.
    pub last_rejection: String,
}

impl CommandTally {
    /// Count the outcome of a command received on input `leaf`.
    pub fn count(&mut self, leaf: &str, outcome: &Result<(), String>) {
        match outcome {
            Ok(()) => self.accepted += 1,
            Err(reason) => {
                self.rejected += 1;
                self.last_rejection = format!("{leaf}: {reason}");
            }
        }
    }

    /// Status of robot `ns`: WARN while commands were rejected since the last report, OK
    /// otherwise; values: sim time, real-time factor over `wall_s`, command totals, the
    /// last rejection, Newton iterations per step, unconverged steps, steps retaken in parts.
    pub fn status(&mut self, ns: &str, sim: &Simulation, wall_s: f64) -> DiagnosticStatus {
        let h = sim.health();
        let value = |key: &str, v: String| KeyValue {
            key: key.into(),
            value: v,
        };
        let recent = self.rejected - self.reported;
        self.reported = self.rejected;
        let (level, message) = if recent > 0 {
            (
                DiagnosticStatus::WARN,
                format!("{recent} command(s) rejected since the last report"),
            )
        } else {
            (DiagnosticStatus::OK, "running".to_string())
        };
        DiagnosticStatus {
            level,
            name: format!("gelsim: {ns}"),
            message,
            hardware_id: ns.to_string(),
            values: vec![
                value("sim_time_s", format!("{:.6}", sim.time_s())),
                value(
                    "real_time_factor",
                    format!("{:.3}", sim.time_s() / wall_s.max(1e-9)),
                ),
                value("accepted_commands", self.accepted.to_string()),
                value("rejected_commands", self.rejected.to_string()),
                value("last_rejection", self.last_rejection.clone()),
                value(
                    "newton_iterations_per_step",
                    format!("{:.3}", h.newton_iterations as f64 / h.steps.max(1) as f64),
                ),
                value("unconverged_steps", h.unconverged_steps.to_string()),
                value("retaken_steps", h.retaken_steps.to_string()),
            ],
        }
    }
}
