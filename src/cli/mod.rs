//! Command-line adapter: `gelsim run`, `check`, `node`, `resim`, `replay`, `serve`,
//! `bench` and `sweep`.

mod bench;
mod node;
mod output;
mod progress;
mod replay;
mod resim;
mod run;
mod serve;
mod sweep;
mod trace;

use crate::bench::sweep::{Axis, Span};
use crate::ros::node::{IpcConfig, RecordTo};
use crate::scene::{Override, SceneSource};
use crate::view;
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// gelsim: reduced-order magneto-photo-elastic simulator for soft hydrogel robots.
#[derive(Debug, Parser)]
#[command(name = "gelsim", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// `value` of the flag `flag` (e.g. `--duration`), if it is a positive number of
/// seconds; otherwise an error naming the flag and the range.
fn positive_seconds(flag: &str, value: f64) -> Result<f64, String> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(format!(
            "{flag} = {value}: must be a positive number of seconds"
        ))
    }
}

/// `--set KEY=VALUE`, for the commands that load scenes.
#[derive(Debug, Args)]
struct Changes {
    /// Change one key of the scene before it is validated: KEY is a dotted path of keys
    /// and list indices (solver.dt_s, lights[0].intensity_mw_per_cm2), VALUE any YAML
    /// (0.008, [0, 0, 1], '{kind: water}'). Repeatable, applied in order (to every scene
    /// given).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<Override>,
}

impl Changes {
    /// The scene file `path` with these changes.
    fn to(&self, path: PathBuf) -> SceneSource {
        SceneSource {
            path,
            overrides: self.set.clone(),
        }
    }
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scene headless and print a summary.
    Run {
        /// Scene file (YAML), e.g. launch_configs/strip_lit.yaml.
        scene: PathBuf,
        #[command(flatten)]
        changes: Changes,
        /// Sim time to run, s (default: the scene's duration_s).
        #[arg(long)]
        duration: Option<f64>,
        /// Also write the summary as JSON here.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write the observation time series as CSV here (centroid, heading, spans,
        /// field, SP, each limb's tip).
        #[arg(long)]
        trace: Option<PathBuf>,
        /// Sim time between trace rows, s.
        #[arg(long, default_value_t = 0.1)]
        trace_interval: f64,
        /// Record every observation to this MCAP file (ROS 2 layout: ros2msg schemas,
        /// CDR payloads; the scene attached). SIGINT (Ctrl-C), SIGTERM or SIGHUP then
        /// stop the run early with the file finished (exit 0).
        #[arg(long)]
        record: Option<PathBuf>,
        /// Recording rate of pose, leg_span, /tf, /clock and applied_field, Hz of sim
        /// time (body_state and markers at a fifth of it, at most 10 Hz); also the rate
        /// of a live Rerun view.
        #[arg(long, default_value_t = 50.0)]
        record_hz: f64,
        /// Stream the run live to a new Rerun viewer (`rerun` on PATH), as `gelsim replay`
        /// shows a recording.
        #[arg(long, group = "live")]
        rerun: bool,
        /// Stream the run live to a running Rerun viewer: host:port or a rerun+http URL.
        #[arg(long, group = "live")]
        rerun_connect: Option<String>,
        /// Save the live Rerun stream to this .rrd file.
        #[arg(long, group = "live")]
        rerun_save: Option<PathBuf>,
    },
    /// Run scenes as a ROS 2 node: publish pose, odometry, leg span, body state, markers,
    /// command outcomes, /tf, /clock and /diagnostics; take light and field commands.
    Node {
        /// Scene files (YAML), one robot each.
        #[arg(required = true)]
        scenes: Vec<PathBuf>,
        #[command(flatten)]
        changes: Changes,
        /// Namespace of each robot, in scene order (default: /<scene file stem>).
        #[arg(long = "namespace")]
        namespaces: Vec<String>,
        /// Real-time factor, `max` to run as fast as possible, or `lockstep` to advance
        /// only when an iceoryx2 client calls step, reset or restore (needs --ipc and one
        /// scene).
        #[arg(long, default_value = "1")]
        rate: String,
        /// Also serve each robot's iceoryx2 services, as `gelsim serve` does (step, reset,
        /// snapshot, restore, state under <ipc-prefix>/<namespace>/). A paced node
        /// (--rate F or max) serves snapshot and state and refuses the others.
        #[arg(long)]
        ipc: bool,
        /// First part of every iceoryx2 service name.
        #[arg(long, default_value = "gelsim", requires = "ipc")]
        ipc_prefix: String,
        /// Snapshots kept per robot over iceoryx2 (the oldest is dropped beyond this).
        #[arg(long, default_value_t = 1024, requires = "ipc")]
        max_snapshots: usize,
        /// DDS domain id, 0 to 232 (default: ROS_DOMAIN_ID when set and not empty, as
        /// ROS 2 nodes do, otherwise 0).
        #[arg(long, value_name = "N", value_parser = crate::ros::names::domain_id)]
        domain_id: Option<u16>,
        /// ROS 2 node name (in namespace /): give each node on a domain its own.
        #[arg(long, default_value = "gelsim", value_parser = crate::ros::names::node_name)]
        node_name: String,
        /// Stop after this much sim time, s (default: run until Ctrl-C).
        #[arg(long)]
        duration: Option<f64>,
        /// Publish rate of pose, leg_span, odom and /tf, Hz of sim time.
        #[arg(long, default_value_t = 50.0)]
        state_hz: f64,
        /// Publish rate of body_state and markers, Hz of sim time.
        #[arg(long, default_value_t = 10.0)]
        body_hz: f64,
        /// Record everything published and every command received (with its outcome)
        /// to this MCAP file (ROS 2 layout) instead of the default file in --record-dir.
        /// SIGINT (Ctrl-C), SIGTERM or SIGHUP finish it and stop the node (exit 0).
        #[arg(long, conflicts_with_all = ["record_dir", "no_record"])]
        record: Option<PathBuf>,
        /// Folder of the default recording `<namespaces>-<UTC start, YYYYMMDDTHHMMSSZ>.mcap`
        /// (created if missing; relative to the working directory).
        #[arg(long, default_value = "recordings", conflicts_with = "no_record")]
        record_dir: PathBuf,
        /// Do not record.
        #[arg(long)]
        no_record: bool,
    },
    /// Re-simulate a recording: rebuild its scene, re-apply its commands, and check that
    /// every recorded observation is reproduced bit for bit (exit 1 at the first mismatch).
    Resim {
        /// The recording (MCAP, from `gelsim run --record` or `gelsim node --record`).
        file: PathBuf,
        /// Use this scene instead of the attached one (one-robot recordings).
        #[arg(long)]
        scene: Option<PathBuf>,
        /// Also write the report as JSON here.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Show a recording in Rerun: the body, floor, field, lights and path in 3D and the
    /// time series, on the sim_time timeline, with a default layout.
    Replay {
        /// The recording (MCAP, from `gelsim run --record` or `gelsim node`).
        file: PathBuf,
        /// Save to this .rrd file (open it with `rerun OUT.rrd`).
        #[arg(long, group = "sink")]
        rrd: Option<PathBuf>,
        /// Stream to a running viewer: host:port or a rerun+http://…/proxy URL.
        #[arg(long, group = "sink")]
        connect: Option<String>,
        /// Start a viewer (`rerun` on PATH) and stream to it (the default).
        #[arg(long, group = "sink")]
        spawn: bool,
    },
    /// Serve a scene in lockstep over iceoryx2 (step, reset, snapshot, restore, state
    /// under <prefix>/<namespace>/); it advances only when a client asks. Ctrl-C stops it.
    Serve {
        /// Scene file (YAML).
        scene: PathBuf,
        #[command(flatten)]
        changes: Changes,
        /// First part of every service name.
        #[arg(long, default_value = "gelsim")]
        prefix: String,
        /// Second part of every service name (default: the scene file stem).
        #[arg(long)]
        namespace: Option<String>,
        /// Snapshots kept by the server (the oldest is dropped beyond this).
        #[arg(long, default_value_t = 1024)]
        max_snapshots: usize,
    },
    /// Work–precision report: run the scene over a grid of step sizes, segments and
    /// chemistry layers, compare each run with a converged reference run, print the
    /// table and write it as CSV, Markdown and an SVG plot.
    Bench {
        /// Scene file (YAML).
        scene: PathBuf,
        #[command(flatten)]
        changes: Changes,
        /// Sim time of every run, s (default: the scene's duration_s).
        #[arg(long)]
        duration: Option<f64>,
        /// Mechanics steps to try, s, comma-separated (default: dt/2, dt, 2 dt, 4 dt).
        #[arg(long, value_delimiter = ',')]
        dt: Option<Vec<f64>>,
        /// Segments per limb or strip, comma-separated (default: n/2, n, 2n).
        #[arg(long, value_delimiter = ',')]
        segments: Option<Vec<u32>>,
        /// Chemistry layers, comma-separated (default: L/4, L/2, L with chemistry).
        #[arg(long, value_delimiter = ',')]
        layers: Option<Vec<u32>>,
        /// The converged reference as DT_S,SEGMENTS,LAYERS (default: dt/8, 4n, 2L).
        #[arg(long, value_delimiter = ',', num_args = 1)]
        reference: Option<Vec<f64>>,
        /// Error bound, %: the report names the fastest run within it (the speed
        /// target's 2 % by default).
        #[arg(long, default_value_t = 2.0)]
        within: f64,
        /// Folder for <scene stem>.csv, .md and .svg.
        #[arg(long, default_value = "benches/reports")]
        out_dir: PathBuf,
    },
    /// Parameter sweep: run the scene once per combination of the values of some of its
    /// keys (in parallel), measure each over the second half of its run, print the table
    /// and write it as CSV.
    Sweep {
        /// Scene file (YAML).
        scene: PathBuf,
        #[command(flatten)]
        changes: Changes,
        /// A key and its values, as a YAML list: field.frequency_hz=[0.3, 0.5, 0.7]
        /// (each value any YAML, as --set takes it). Repeatable: every combination runs,
        /// the first key varying slowest.
        #[arg(long = "vary", value_name = "KEY=[V1, V2, ...]", required = true)]
        vary: Vec<Axis>,
        /// Sim time of every run, s (default: the scene's duration_s).
        #[arg(long)]
        duration: Option<f64>,
        /// Start of every run's measuring window, s (default: half the run).
        #[arg(long)]
        from: Option<f64>,
        /// Runs at a time (0: one per core).
        #[arg(long, default_value_t = 0)]
        jobs: usize,
        /// Also write the table as CSV here.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Validate a scene and print which sub-models will run and why.
    Check {
        /// Scene file (YAML).
        scene: PathBuf,
        #[command(flatten)]
        changes: Changes,
    },
}

/// Entry point of the `gelsim` binary.
pub fn main() -> ExitCode {
    ignore_file_size_signal();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run {
            scene,
            changes,
            duration,
            out,
            trace,
            trace_interval,
            record,
            record_hz,
            rerun,
            rerun_connect,
            rerun_save,
        } => run::run(
            &changes.to(scene),
            duration,
            out.as_deref(),
            trace.as_deref().map(|p| (p, trace_interval)),
            record.as_deref(),
            record_hz,
            (rerun || rerun_connect.is_some() || rerun_save.is_some())
                .then(|| view::Sink::from_choice(rerun_save, rerun_connect)),
        ),
        Command::Check { scene, changes } => run::check(&changes.to(scene)),
        Command::Sweep {
            scene,
            changes,
            vary,
            duration,
            from,
            jobs,
            out,
        } => sweep::sweep(
            &changes.to(scene),
            &vary,
            Span {
                duration_s: duration,
                window_from_s: from,
            },
            jobs,
            out.as_deref(),
        ),
        Command::Replay {
            file,
            rrd,
            connect,
            spawn: _,
        } => replay::replay(&file, &view::Sink::from_choice(rrd, connect)),
        Command::Serve {
            scene,
            changes,
            prefix,
            namespace,
            max_snapshots,
        } => serve::serve(
            &changes.to(scene),
            &prefix,
            namespace.as_deref(),
            max_snapshots,
        ),
        Command::Bench {
            scene,
            changes,
            duration,
            dt,
            segments,
            layers,
            reference,
            within,
            out_dir,
        } => bench::bench(
            &changes.to(scene),
            bench::GridArgs {
                duration_s: duration,
                dt_s: dt,
                segments,
                layers,
                reference,
            },
            within,
            &out_dir,
        ),
        Command::Resim { file, scene, out } => {
            resim::resim(&file, scene.as_deref(), out.as_deref())
        }
        Command::Node {
            scenes,
            changes,
            namespaces,
            rate,
            ipc,
            ipc_prefix,
            max_snapshots,
            domain_id,
            node_name,
            duration,
            state_hz,
            body_hz,
            record,
            record_dir,
            no_record,
        } => node::node(
            &scenes
                .into_iter()
                .map(|path| changes.to(path))
                .collect::<Vec<_>>(),
            &namespaces,
            &rate,
            ipc.then_some(IpcConfig {
                prefix: ipc_prefix,
                max_snapshots,
            }),
            domain_id,
            &node_name,
            duration,
            state_hz,
            body_hz,
            match (record, no_record) {
                (_, true) => RecordTo::Off,
                (Some(file), false) => RecordTo::File(file),
                (None, false) => RecordTo::Folder(record_dir),
            },
        ),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

/// A file-size limit (`ulimit -f`) then fails the write with EFBIG, reported like a full
/// disk, instead of killing the process with SIGXFSZ mid-record.
fn ignore_file_size_signal() {
    #[cfg(unix)]
    // SAFETY: sets SIGXFSZ's disposition to "ignore" (no handler runs), before any other
    // thread exists.
    unsafe {
        libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
    }
}
