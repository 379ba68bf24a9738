//! `--trace FILE.csv`: the observation time series as CSV, one row per interval.

use crate::sim::observation::Observation;
use crate::sim::schedule::Every;
use std::fs::File;
use std::io::{BufWriter, Write};

const HEADER: &str = "time_s,centroid_x_m,centroid_y_m,centroid_z_m,heading_rad,\
                      leg_span_m,arm_span_m,travelled_m,path_length_m,field_x_t,field_y_t,field_z_t,\
                      mean_sp_fraction";

/// A CSV writer that keeps one row per `interval_s` of sim time.
pub struct Trace {
    out: BufWriter<File>,
    schedule: Every,
}

impl Trace {
    /// Write the header into `file` (emptied, opened by [`super::output::LateFile`]): the
    /// columns of [`HEADER`], then each limb's tip (`tip_<limb>_x_m`, `_y_m`, `_z_m`) in
    /// the order of `first`'s limbs. `interval_s` is checked by the caller.
    pub fn create(file: File, interval_s: f64, first: &Observation) -> Result<Self, String> {
        let mut out = BufWriter::new(file);
        let mut header = HEADER.to_string();
        for limb in &first.limbs {
            for axis in ["x", "y", "z"] {
                header.push_str(&format!(",tip_{}_{axis}_m", limb.name));
            }
        }
        writeln!(out, "{header}").map_err(|e| e.to_string())?;
        Ok(Trace {
            out,
            schedule: Every::period(interval_s),
        })
    }

    /// Whether a row is due at sim time `t_s` (then the next one is scheduled).
    pub fn due(&mut self, t_s: f64) -> bool {
        self.schedule.due(t_s)
    }

    /// Write one row.
    pub fn write(&mut self, o: &Observation) -> std::io::Result<()> {
        let c = o.centroid_m;
        let b = o.field_t;
        write!(
            self.out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{}",
            o.time_s,
            c[0],
            c[1],
            c[2],
            o.heading_rad,
            o.leg_span_m,
            o.arm_span_m.map_or(String::new(), |a| a.to_string()),
            o.travelled_m,
            o.path_length_m,
            b[0],
            b[1],
            b[2],
            o.mean_sp_fraction
        )?;
        for limb in &o.limbs {
            let t = limb.tip_m;
            write!(self.out, ",{},{},{}", t[0], t[1], t[2])?;
        }
        writeln!(self.out)
    }

    /// Flush to disk.
    pub fn finish(mut self) -> std::io::Result<()> {
        self.out.flush()
    }
}
