//! `gelsim node`: robots as a ROS 2 node over `ros2-client` (DDS, no ROS 2 install).
//!
//! Per robot namespace `<ns>`: publishes `<ns>/pose` (geometry_msgs/PoseStamped),
//! `<ns>/odom` (nav_msgs/Odometry), `<ns>/leg_span`, `<ns>/body_state` (gelsim_msgs),
//! `<ns>/markers` (visualization_msgs/MarkerArray) and `<ns>/command_outcomes`
//! (diagnostic_msgs/DiagnosticArray, one per command taken); subscribes `<ns>/light`,
//! `<ns>/field` (gelsim_msgs) and `<ns>/magnetic_field` (sensor_msgs/MagneticField).
//! Shared: `/tf` (world → `<ns>/base_link`), `/clock` (rosgraph_msgs/Clock, sim time)
//! and `/diagnostics` (once per wall second). Every stamp is sim time. State topics are reliable and
//! transient-local with depth 1, so a subscriber that joins late gets the current state.
//!
//! With [`NodeConfig::ipc`] each robot also serves the iceoryx2 services of `gelsim serve`
//! (`step`, `reset`, `snapshot`, `restore`, `state`) under `<prefix>/<ns>`, answered by
//! the same [`Endpoint`] code. Under [`Pacing::Lockstep`] the node advances only when a
//! client calls; paced nodes refuse `step`, `reset` and `restore`.

mod ipc_calls;
mod outputs;
mod recording;
mod robot;

use crate::ipc::{Endpoint, ServiceNames};
use crate::record::{self, Ending, Recorder};
use crate::ros::names;
use crate::scene::Scene;
use crate::sim::lockstep::LocalSim;
use crate::sim::submodels::Drive;
use crate::sim::{SimError, Simulation};
use ipc_calls::{Paced, Stepped};
use outputs::Outputs;
use recording::{Recording, recording_stem};
use robot::{Robot, RobotIo, RobotView};
use ros2_client::{Context, ContextOptions, NodeName, NodeOptions};
use std::error::Error;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// World frame of every pose and transform.
pub const WORLD_FRAME: &str = "world";

/// How fast sim time runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pacing {
    /// Sim time = factor × wall time.
    RealTime(f64),
    /// As fast as the machine allows.
    Max,
    /// Only when an IPC client asks (`step`, `reset`, `restore`): needs
    /// [`NodeConfig::ipc`] and exactly one robot (/clock is one time for the whole node).
    Lockstep,
}

impl Pacing {
    /// As `--rate` takes it: the factor, `max` or `lockstep`.
    fn flag(&self) -> String {
        match self {
            Pacing::RealTime(f) => f.to_string(),
            Pacing::Max => "max".into(),
            Pacing::Lockstep => "lockstep".into(),
        }
    }
}

/// The iceoryx2 services of a node's robots.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct IpcConfig {
    /// First part of the service names: robot `<ns>` serves under `<prefix>/<ns>`.
    pub prefix: String,
    /// Snapshots kept per robot (the oldest is dropped beyond this), ≥ 1.
    pub max_snapshots: usize,
}

/// Publish rates, Hz: in sim time, but `/diagnostics` in wall time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PublishRates {
    /// `pose`, `leg_span`, `/tf`.
    pub state_hz: f64,
    /// `body_state` and `markers`.
    pub body_hz: f64,
    /// `/clock`.
    pub clock_hz: f64,
    /// `/diagnostics`, per wall second.
    pub diagnostics_hz: f64,
}

impl Default for PublishRates {
    fn default() -> Self {
        PublishRates {
            state_hz: 50.0,
            body_hz: 10.0,
            clock_hz: 100.0,
            diagnostics_hz: 1.0,
        }
    }
}

/// What `gelsim node` runs.
#[derive(Debug, Clone)]
pub struct NodeConfig {
    /// Each robot's scene and namespace (e.g. `/walker1`).
    pub robots: Vec<(Scene, String)>,
    /// Pacing against the wall clock.
    pub pacing: Pacing,
    /// DDS domain, in [0, 232] ([`names::MAX_DOMAIN_ID`]).
    pub domain_id: u16,
    /// ROS 2 node name, in namespace `/` (checked by [`names::node_name`]).
    pub node_name: String,
    /// Publish rates.
    pub rates: PublishRates,
    /// Stop after this much sim time, s (`None`: until SIGINT/SIGTERM/SIGHUP).
    pub duration_s: Option<f64>,
    /// Where everything published and every command received (with its outcome) is
    /// recorded (see `crate::record`).
    pub record: RecordTo,
    /// Serve each robot over iceoryx2 too (`None`: DDS only).
    pub ipc: Option<IpcConfig>,
}

/// Where `gelsim node` records.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RecordTo {
    /// Nowhere.
    Off,
    /// This MCAP file (created or truncated).
    File(PathBuf),
    /// `<folder>/<namespaces>-<UTC start time>.mcap` (see [`Recorder::create_in`]).
    Folder(PathBuf),
}

/// Longest wait of an idle lockstep node for a request, before it looks at its stop flag.
const LOCKSTEP_IDLE_WAIT: Duration = Duration::from_millis(50);

/// Check a configuration before anything runs.
fn check(config: &NodeConfig) -> Result<(), Box<dyn Error>> {
    names::domain_id(&config.domain_id.to_string())
        .map_err(|e| format!("domain id {}: {e}", config.domain_id))?;
    // `gelsim node` has checked these, with its hints; here for every other caller.
    for (_, ns) in &config.robots {
        names::check_namespace(ns)?;
    }
    if config.pacing == Pacing::Lockstep {
        if config.ipc.is_none() {
            return Err(
                "--rate lockstep needs --ipc: the node then advances only when an iceoryx2 \
                 client calls step"
                    .into(),
            );
        }
        if config.robots.len() != 1 {
            return Err(format!(
                "--rate lockstep runs one robot, {} scenes given: /clock is one sim time for \
                 the node, and robots stepped by separate clients would each have their own; \
                 run one `gelsim node --rate lockstep --ipc` per robot (each on its own \
                 --domain-id)",
                config.robots.len()
            )
            .into());
        }
    }
    Ok(())
}

/// Open the IPC endpoint of each robot (first thing: a second node or server on the same
/// names fails here, before anything runs).
fn open_endpoints(config: &NodeConfig, sims: &[LocalSim]) -> Result<Vec<Endpoint>, Box<dyn Error>> {
    let Some(ipc) = &config.ipc else {
        return Ok(Vec::new());
    };
    // iceoryx2 logs its own view of every failure; the error returned says what it means.
    iceoryx2::prelude::set_log_level_from_env_or(iceoryx2::prelude::LogLevel::Fatal);
    let mut endpoints = Vec::with_capacity(sims.len());
    for (sim, (_, ns)) in sims.iter().zip(&config.robots) {
        let names = ServiceNames::new(&ipc.prefix, ns)?;
        let endpoint = Endpoint::open(names, ipc.max_snapshots, &sim.simulation().observe())?;
        if endpoint.cleaned_dead_nodes() > 0 {
            eprintln!(
                "removed the stale resources of {} dead node(s)",
                endpoint.cleaned_dead_nodes()
            );
        }
        eprintln!(
            "robot {ns}: serving {}/{{step,reset,snapshot,restore,state}} over iceoryx2{}",
            endpoint.names().root(),
            if config.pacing == Pacing::Lockstep {
                ""
            } else {
                " (paced: step, reset and restore are refused)"
            }
        );
        endpoints.push(endpoint);
    }
    Ok(endpoints)
}

/// Run the node until the duration is reached or SIGINT, SIGTERM or SIGHUP arrives (a
/// signal is the normal end: the recording is finished and the node returns `Ok`).
pub fn run(config: &NodeConfig) -> Result<(), Box<dyn Error>> {
    check(config)?;
    let sims = config
        .robots
        .iter()
        .map(|(scene, _)| Simulation::from_scene_for(scene, Drive::Commanded).map(LocalSim::new))
        .collect::<Result<Vec<_>, _>>()?;
    let mut endpoints = open_endpoints(config, &sims)?;
    // The recording file is created next: an unwritable path fails before anything runs.
    let mut rec = match &config.record {
        RecordTo::Off => None,
        RecordTo::File(path) => Some(Recorder::create(path)?),
        RecordTo::Folder(dir) => Some(Recorder::create_in(
            dir,
            &recording_stem(&config.robots),
            chrono::Utc::now(),
        )?),
    };
    if let Some(rec) = &rec {
        eprintln!("recording to {}", rec.path().display());
    }
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        ctrlc::set_handler(move || stop.store(true, Ordering::SeqCst))?;
    }
    let context = Context::with_options(ContextOptions::new().domain_id(config.domain_id))?;
    let mut node = context.new_node(NodeName::new("/", &config.node_name)?, NodeOptions::new())?;
    eprintln!(
        "ROS 2 node /{} on DDS domain {}",
        config.node_name, config.domain_id
    );
    let spinner = node.spinner()?;
    std::thread::spawn(move || futures::executor::block_on(spinner.spin()));
    let mut robots = Vec::with_capacity(sims.len());
    for (sim, (_, ns)) in sims.into_iter().zip(&config.robots) {
        robots.push(Robot {
            sim,
            io: RobotIo::new(&mut node, ns)?,
        });
    }
    if let Some(rec) = &mut rec {
        let rates = record::Rates {
            state_hz: config.rates.state_hz,
            body_hz: config.rates.body_hz,
            diagnostics_hz: config.rates.diagnostics_hz,
        };
        for (r, (scene, ns)) in robots.iter_mut().zip(&config.robots) {
            // The scene as loaded (normalised YAML, which loads to the same scene).
            let name = if config.robots.len() == 1 {
                "scene.yaml".to_string()
            } else {
                record::read::robot_scene_name(ns)
            };
            rec.attach(&name, "application/yaml", 0.0, scene.to_yaml().as_bytes())?;
            rec.metadata(
                "gelsim",
                record::run_metadata(scene, None, r.sim.simulation(), ns, &rates),
            )?;
            record::declare_robot_topics(rec, ns)?;
        }
        // Everything so far on disk: a full disk fails here, before the simulation.
        rec.flush()?;
    }
    let mut rec = rec.map_or(Recording::Off, |r| Recording::On(Box::new(r)));
    let mut outputs = Outputs::new(&mut node, config.rates)?;
    for (scene, ns) in &config.robots {
        eprintln!("robot {ns}: scene \"{}\"; sub-models:", scene.name);
    }
    for r in &robots {
        eprint!("{}", r.sim.simulation().submodels());
    }
    let outcome = if config.pacing == Pacing::Lockstep {
        run_lockstep(
            config,
            &mut robots[0],
            &mut endpoints[0],
            &mut outputs,
            &mut rec,
            &stop,
        )
    } else {
        run_paced(
            config,
            &mut robots,
            &mut endpoints,
            &mut outputs,
            &mut rec,
            &stop,
        )
    };
    let t = match outcome {
        Ok(t) => t,
        Err(e) => {
            // The recording is finished, holding everything up to the last sound state,
            // and says why the node stopped.
            if let Recording::On(rec) = std::mem::replace(&mut rec, Recording::Off) {
                let at_s = robots
                    .iter()
                    .map(|r| r.sim.simulation().time_s())
                    .fold(0.0, f64::max);
                let text = e.to_string();
                let ending = match e.downcast_ref::<RobotDiverged>() {
                    Some(_) => Ending::Diverged(&text),
                    None => Ending::Failed(&text),
                };
                rec.finish(ending, at_s)?;
            }
            return Err(e);
        }
    };
    let wall = outputs.wall_s();
    eprintln!(
        "stopped at t = {t:.3} s sim after {wall:.3} s wall (real-time factor {:.2})",
        t / wall.max(1e-9)
    );
    for r in &robots {
        eprintln!(
            "robot {}: {} command(s) accepted, {} rejected",
            r.io.namespace, r.io.commands.accepted, r.io.commands.rejected
        );
    }
    match rec {
        Recording::Off => Ok(()),
        Recording::On(rec) => {
            let ending = if stop.load(Ordering::SeqCst) {
                Ending::Interrupted
            } else {
                Ending::Completed
            };
            let summary = rec.finish(ending, t)?;
            eprintln!(
                "recorded {} messages to {} ({:.1} kB)",
                summary.messages.values().sum::<u64>(),
                summary.path.display(),
                summary.bytes as f64 / 1e3
            );
            Ok(())
        }
        Recording::Failed { error, at_s } => Err(format!(
            "{error} at t = {at_s:.3} s sim; the simulation ran on without recording"
        )
        .into()),
    }
}

/// A status line every 5 s of wall time.
struct Progress(Instant);

impl Progress {
    fn line(&mut self, t_s: f64, wall_s: f64) {
        if self.0.elapsed() >= Duration::from_secs(5) {
            self.0 = Instant::now();
            eprintln!(
                "t = {t_s:.1} s sim, real-time factor {:.2}",
                t_s / wall_s.max(1e-9)
            );
        }
    }
}

/// A robot of a paced node diverged (the node stops; its recording ends `diverged`).
#[derive(Debug, thiserror::Error)]
#[error("robot {namespace}: {source}")]
struct RobotDiverged {
    namespace: String,
    source: SimError,
}

/// The paced loop: advance on the wall clock (or as fast as possible), answering IPC
/// requests (snapshot only) every tick; returns the sim time reached, s.
fn run_paced(
    config: &NodeConfig,
    robots: &mut [Robot],
    endpoints: &mut [Endpoint],
    outputs: &mut Outputs,
    rec: &mut Recording,
    stop: &AtomicBool,
) -> Result<f64, Box<dyn Error>> {
    // The node ticks at the smallest robot step; a robot with a longer step advances
    // whenever its next step ends by the tick, so its stamps may lead /clock by up to half
    // its step unless the steps are integer multiples of each other.
    let dt = robots
        .iter()
        .map(|r| r.sim.simulation().dt_s())
        .fold(f64::INFINITY, f64::min);
    let mut t = 0.0;
    let mut progress = Progress(Instant::now());
    loop {
        let mut views: Vec<RobotView<'_>> = robots.iter_mut().map(Robot::view).collect();
        if let Some(observations) = outputs.publish_due(t, &mut views, rec)? {
            for (endpoint, o) in endpoints.iter_mut().zip(&observations) {
                endpoint.publish_state(o);
            }
        }
        progress.line(t, outputs.wall_s());
        if stop.load(Ordering::SeqCst) || config.duration_s.is_some_and(|d| t + 0.5 * dt >= d) {
            return Ok(t);
        }
        for r in robots.iter_mut() {
            r.io.take_commands(r.sim.simulation_mut(), rec)?;
        }
        for (robot, endpoint) in robots.iter_mut().zip(endpoints.iter_mut()) {
            let pacing = config.pacing;
            endpoint.poll(&mut Paced { robot, pacing });
        }
        t += dt;
        for r in robots.iter_mut() {
            let sim = r.sim.simulation_mut();
            while sim.time_s() + 0.5 * sim.dt_s() <= t {
                // A diverged robot stops the node.
                sim.step().map_err(|source| RobotDiverged {
                    namespace: r.io.namespace.clone(),
                    source,
                })?;
            }
        }
        if let Pacing::RealTime(factor) = config.pacing {
            let target = Duration::from_secs_f64(t / factor);
            if let Some(wait) = target.checked_sub(outputs.started.elapsed()) {
                std::thread::sleep(wait);
            }
        }
    }
}

/// The lockstep loop: the robot advances only in the calls of IPC clients (publishing as
/// it goes); returns the sim time reached, s. A diverged robot fails its call and the node
/// goes on serving (a client can reset or restore).
fn run_lockstep(
    config: &NodeConfig,
    robot: &mut Robot,
    endpoint: &mut Endpoint,
    outputs: &mut Outputs,
    rec: &mut Recording,
    stop: &AtomicBool,
) -> Result<f64, Box<dyn Error>> {
    {
        // The initial state, as a paced node publishes it.
        let (sim, io) = robot.view();
        outputs.publish_due(sim.time_s(), &mut [(sim, io)], rec)?;
    }
    let mut progress = Progress(Instant::now());
    loop {
        let (t, dt) = {
            let sim = robot.sim.simulation();
            (sim.time_s(), sim.dt_s())
        };
        progress.line(t, outputs.wall_s());
        if stop.load(Ordering::SeqCst) || config.duration_s.is_some_and(|d| t + 0.5 * dt >= d) {
            return Ok(t);
        }
        let mut fatal = None;
        endpoint.serve_next(
            LOCKSTEP_IDLE_WAIT,
            &mut Stepped {
                robot: &mut *robot,
                outputs: &mut *outputs,
                rec: &mut *rec,
                fatal: &mut fatal,
            },
        )?;
        if let Some(e) = fatal {
            return Err(e);
        }
        // An idle node still reports on /diagnostics and flushes what its last calls
        // recorded, as a paced one does within a second.
        {
            let (sim, io) = robot.view();
            outputs.publish_diagnostics_if_due(sim.time_s(), &mut [(sim, io)], rec)?;
        }
        rec.with(t, Recorder::flush_if_due);
    }
}
